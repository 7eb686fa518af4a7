#include "sphereguard/abi/layout.hpp"

namespace sphereguard {

std::vector<TypeLayout> library_type_layouts() {
  return caller_type_layouts();  // compiled here, with the library's flags
}

std::vector<std::string> layout_mismatches(const std::vector<TypeLayout>& caller) {
  const std::vector<TypeLayout> library = library_type_layouts();
  std::vector<std::string> out;
  if (caller.size() != library.size()) {
    out.push_back("type count: " + std::to_string(caller.size()) + " here vs " +
                  std::to_string(library.size()) + " in the library (mismatched headers)");
    return out;
  }
  for (std::size_t i = 0; i < caller.size(); ++i) {
    const TypeLayout &c = caller[i], &l = library[i];
    if (c.size == l.size && c.align == l.align) continue;
    out.push_back(std::string(c.name) + ": " + std::to_string(c.size) + "/" +
                  std::to_string(c.align) + " here vs " + std::to_string(l.size) + "/" +
                  std::to_string(l.align) + " in the library");
  }
  return out;
}

}  // namespace sphereguard
