#include "cli/args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace swarm::cli {

ArgParser::ArgParser(std::string usage, std::string summary) : usage_(std::move(usage)), summary_(std::move(summary)) {}

void ArgParser::positional(std::string name, std::string help, std::string* out, bool required) {
  Spec spec{std::move(name), "", std::move(help), out};
  spec.required = required;
  positionals_.push_back(std::move(spec));
}
void ArgParser::option(std::string flag, std::string value_name, std::string help, std::string* out) {
  options_.push_back({std::move(flag), std::move(value_name), std::move(help), out});
}
void ArgParser::repeated(std::string flag, std::string value_name, std::string help, std::vector<std::string>* out) {
  options_.push_back({std::move(flag), std::move(value_name), std::move(help), nullptr, out});
}
void ArgParser::flag(std::string flag, std::string help, bool* out) {
  options_.push_back({std::move(flag), "", std::move(help), nullptr, nullptr, out});
}

ArgParser::Spec* ArgParser::find(const std::string& flag) {
  for (auto& spec : options_)
    if (spec.flag == flag) return &spec;
  return nullptr;
}

bool ArgParser::parse(const std::vector<std::string>& args) {
  std::size_t next_positional = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(help().c_str(), stdout);
      return false;
    }
    if (arg.rfind("--", 0) == 0) {
      std::string value;
      bool inline_value = false;
      if (const auto eq = arg.find('='); eq != std::string::npos) {
        value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
        inline_value = true;
      }
      Spec* spec = find(arg);
      if (!spec) throw UsageError("unknown option '" + arg + "' (see --help)");
      if (spec->toggle) {
        if (inline_value) throw UsageError("option " + arg + " takes no value");
        *spec->toggle = true;
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= args.size()) throw UsageError("option " + arg + " needs a value: " + spec->value_name);
        value = args[++i];
      }
      if (spec->list) {
        spec->list->push_back(value);
      } else {
        if (spec->seen) throw UsageError("option " + arg + " is given twice");
        *spec->text = value;
      }
      spec->seen = true;
      continue;
    }
    if (next_positional >= positionals_.size()) throw UsageError("unexpected argument '" + arg + "' (see --help)");
    *positionals_[next_positional++].text = arg;
  }
  if (next_positional < positionals_.size() && positionals_[next_positional].required)
    throw UsageError("missing argument " + positionals_[next_positional].flag + " (see --help)");
  return true;
}

std::string ArgParser::help() const {
  std::ostringstream out;
  out << "usage: " << usage_ << "\n\n" << summary_ << "\n";
  if (!positionals_.empty()) {
    out << "\narguments:\n";
    for (const auto& p : positionals_) out << "  " << p.flag << "\n      " << p.help << "\n";
  }
  out << "\noptions:\n";
  for (const auto& o : options_) {
    out << "  " << o.flag << (o.value_name.empty() ? "" : " " + o.value_name) << "\n      " << o.help << "\n";
  }
  out << "  --help\n      show this help\n";
  return out.str();
}

std::uint64_t to_unsigned(const std::string& option, const std::string& text, std::uint64_t lo, std::uint64_t hi) {
  bool digits = !text.empty();
  for (char c : text) digits = digits && c >= '0' && c <= '9';
  errno = 0;
  const unsigned long long value = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
  if (!digits || errno != 0 || value < lo || value > hi)
    throw UsageError(option + " '" + text + "': expected an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return value;
}

double to_real(const std::string& option, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream allowed;
    allowed << "[" << lo << ", " << hi << "]";
    throw UsageError(option + " '" + text + "': expected a number in " + allowed.str());
  }
  return value;
}

std::vector<int> to_int_list(const std::string& option, const std::string& text, int lo, int hi) {
  std::vector<int> values;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ','))
    values.push_back(static_cast<int>(to_unsigned(option, item, static_cast<std::uint64_t>(lo),
                                                  static_cast<std::uint64_t>(hi))));
  if (values.empty()) throw UsageError(option + ": expected a comma-separated list of integers");
  return values;
}

}  // namespace swarm::cli
