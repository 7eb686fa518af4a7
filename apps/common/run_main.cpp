#include "common/run_main.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>

#include "common/did_you_mean.hpp"
#include "sphereguard/core/error.hpp"
#include "sphereguard/simd/kernel_isa.hpp"

namespace sphereguard::app {

const char* const kExitCodesHelp =
    "Exit codes: 0 success; 1 an unsafe or failed result (the outputs are still written); 2 bad "
    "input or a bad command line (the message names the file, line, field or option); 3 internal "
    "error (a bug: please report it with the input); 4 an output file could not be written "
    "(docs/formats.md, \"Exit codes\").";

constexpr auto npos = std::string::npos;

CLI::Validator whole_number_64() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == npos;
        errno = 0;
        if (digits) (void)std::strtoull(text.c_str(), nullptr, 10);
        if (!digits || errno == ERANGE) {
          return "expected a whole number from 0 to 18446744073709551615, got '" + text + "'";
        }
        return {};
      },
      "UINT64");
}

int run_main(CLI::App& app, int argc, char** argv, const char* program,
             const std::function<int()>& run, const char* memory_hint) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0) {  // not --help or --version
      const std::string unknown = unknown_name_message(app, argc, argv);
      if (!unknown.empty()) {
        std::fprintf(stderr, "%s: error: %s\nRun with --help for more information.\n", program,
                     unknown.c_str());
        return 2;
      }
    }
    if (e.get_exit_code() == 0) return app.exit(e);  // prints the help or the version
    std::fprintf(stderr, "%s: error: %s\nRun with --help for more information.\n", program,
                 e.what());
    return 2;
  }
  try {
    kernel_isa();  // a bad SPHEREGUARD_ISA is refused here, before any query can meet it
    return run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 2;
  } catch (const IoError& e) {
    std::fprintf(stderr, "%s: cannot write output: %s\n", program, e.what());
    return 4;
  } catch (const std::bad_alloc&) {
    // Inputs are bounded before the work (size estimates); this is the last resort.
    std::fprintf(stderr, "%s: error: out of memory: input too large (%s)\n", program, memory_hint);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", program, e.what());
    return 3;
  }
}

}  // namespace sphereguard::app
