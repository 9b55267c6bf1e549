#pragma once
// A small command-line parser: named options, flags, repeated options and
// positionals, with generated --help. Bad usage throws UsageError.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ArgParser {
 public:
  ArgParser(std::string usage, std::string summary);

  // Positionals are required unless `required` is false (then they come last).
  void positional(std::string name, std::string help, std::string* out, bool required = true);
  void option(std::string flag, std::string value_name, std::string help, std::string* out);
  void repeated(std::string flag, std::string value_name, std::string help, std::vector<std::string>* out);
  void flag(std::string flag, std::string help, bool* out);

  // Returns false when --help was asked for (the help is printed to stdout).
  bool parse(const std::vector<std::string>& args);
  std::string help() const;

 private:
  struct Spec {
    std::string flag, value_name, help;
    std::string* text = nullptr;
    std::vector<std::string>* list = nullptr;
    bool* toggle = nullptr;
    bool seen = false;
    bool required = true;
  };
  Spec* find(const std::string& flag);

  std::string usage_, summary_;
  std::vector<Spec> options_;
  std::vector<Spec> positionals_;
};

// Converters that name the option in their errors.
std::uint64_t to_unsigned(const std::string& option, const std::string& text, std::uint64_t lo, std::uint64_t hi);
double to_real(const std::string& option, const std::string& text, double lo, double hi);
std::vector<int> to_int_list(const std::string& option, const std::string& text, int lo, int hi);

}  // namespace swarm::cli
