#include "common/did_you_mean.hpp"

#include <algorithm>
#include <cctype>

namespace sphereguard::app {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // d[i][j]: distance between the first i characters of a and the first j of b.
  const std::size_t w = b.size() + 1;
  std::vector<std::size_t> d((a.size() + 1) * w);
  for (std::size_t i = 0; i <= a.size(); ++i) d[i * w] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      std::size_t best =
          std::min({d[(i - 1) * w + j] + 1, d[i * w + j - 1] + 1, d[(i - 1) * w + j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        best = std::min(best, d[(i - 2) * w + j - 2] + 1);
      }
      d[i * w + j] = best;
    }
  }
  return d.back();
}

std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates) {
  if (word.size() >= 3) {
    const std::string* prefix_of = nullptr;
    int count = 0;
    for (const std::string& c : candidates) {
      if (c.size() > word.size() && c.compare(0, word.size(), word) == 0) {
        prefix_of = &c;
        ++count;
      }
    }
    if (count == 1) return *prefix_of;
  }
  std::string best;
  std::size_t best_distance = 0;
  for (const std::string& c : candidates) {
    const std::size_t limit = std::clamp<std::size_t>(c.size() / 3, 1, 3);
    const std::size_t d = edit_distance(word, c);
    if (d <= limit && (best.empty() || d < best_distance)) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

namespace {

std::string unknown(const char* what, const std::string& word, const std::string& nearest) {
  std::string message = std::string("unknown ") + what + " `" + word + "`";
  if (!nearest.empty()) message += "; did you mean `" + nearest + "`?";
  return message;
}

// The long option names of `app` with their dashes ("--scene"), compared without them.
std::string nearest_option(const CLI::App& app, const std::string& name) {
  std::vector<std::string> names;
  for (const CLI::Option* opt : app.get_options()) {
    for (const std::string& lname : opt->get_lnames()) names.push_back(lname);
  }
  const std::string nearest = nearest_name(name.substr(2), names);
  return nearest.empty() ? nearest : "--" + nearest;
}

}  // namespace

std::string unknown_name_message(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string token = argv[i];
    if (token == "--") break;
    if (token.size() > 2 && token.compare(0, 2, "--") == 0) {
      const std::string name = token.substr(0, token.find('='));
      if (current->get_option_no_throw(name) == nullptr) {
        return unknown("option", name, nearest_option(*current, name));
      }
    } else if (token.size() >= 2 && token[0] == '-' &&
               std::isalpha(static_cast<unsigned char>(token[1]))) {
      const std::string name = token.substr(0, 2);
      if (current->get_option_no_throw(name) == nullptr) return unknown("option", name, "");
    } else if (!current->get_subcommands({}).empty() && token[0] != '-') {
      // Where subcommands are expected (the tool's own options take no values), a word names one.
      std::vector<std::string> names;
      const CLI::App* next = nullptr;
      for (const CLI::App* sub : current->get_subcommands({})) {
        names.push_back(sub->get_name());
        if (sub->check_name(token)) next = sub;
      }
      if (next == nullptr) return unknown("command", token, nearest_name(token, names));
      current = next;
    }
  }
  return "";
}

}  // namespace sphereguard::app
