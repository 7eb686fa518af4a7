#include "common/run_main.hpp"

#include <cstdio>
#include <exception>
#include <new>

#include "sphereguard/core/error.hpp"

namespace sphereguard::app {

int run_main(CLI::App& app, int argc, char** argv, const char* program,
             const std::function<int()>& run, const char* memory_hint) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, the version or the parse error
    return code == 0 ? 0 : 2;
  }
  try {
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
