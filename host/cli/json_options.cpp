#include "json_options.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "cli_common.hpp"
#include "evoik/errors.hpp"

namespace evoik::cli {

namespace {

/// A JSON number as the CLI's flags read it: integral values below 2^53
/// without a fraction (1000.0, as Python writes a float, is 1000).
std::string number_argument(const nlohmann::json& v) {
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::floor(x) == x && std::abs(x) < 9007199254740992.0) return std::to_string(static_cast<long long>(x));
  }
  return v.dump();
}

}  // namespace

std::vector<std::string> option_arguments(const nlohmann::json& j, const std::vector<OptionKey>& keys, const std::string& what,
                                          const std::function<std::string(const std::string& key)>& hint) {
  if (!j.is_object()) throw InputError(what + ": expected an object of flags, found " + a_json_type(j));
  std::vector<std::string> args;
  for (const auto& [key, value] : j.items()) {
    const auto k = std::find_if(keys.begin(), keys.end(), [&key = key](const OptionKey& o) { return key == o.name; });
    if (k == keys.end()) {
      std::string known;
      for (const OptionKey& o : keys) known += (known.empty() ? "" : ", ") + std::string(o.name);
      throw InputError(what + ": expected one of " + known + ", found key " + quote_value(key) + (hint ? hint(key) : std::string()));
    }
    const std::string at = what + ": " + key + ": ";
    const OptionKind kind = k->kind;
    if (kind == OptionKind::Flag) {
      if (!value.is_boolean()) throw InputError(at + "expected true or false, found " + a_json_type(value));
      if (value.get<bool>()) args.push_back("--" + key);
    } else if (kind == OptionKind::Device && !value.is_string()) {  // an index, as --device takes it
      const std::string index = value.is_number() ? number_argument(value) : std::string();
      if (index.empty() || !std::all_of(index.begin(), index.end(), [](char c) { return c >= '0' && c <= '9'; }))
        throw InputError(at + "expected a device index (an integer from 0, as evoik devices lists them) or a name substring, found " +
                         (value.is_number() ? value.dump() : a_json_type(value)));
      args.push_back("--" + key + "=" + index);
    } else if (kind == OptionKind::Text || ((kind == OptionKind::Seed || kind == OptionKind::Device) && value.is_string())) {
      if (!value.is_string()) throw InputError(at + "expected a string, found " + a_json_type(value));
      const std::string v = value.get<std::string>();
      if (v.empty()) throw InputError(at + "expected a non-empty string (leave the key out for the default), found \"\"");
      if (v.find('\0') != std::string::npos) throw InputError(at + "expected text without NUL characters, found " + quote_value(v));
      args.push_back("--" + key + "=" + v);
    } else {
      if (!value.is_number())
        throw InputError(at + "expected a number" + (kind == OptionKind::Seed ? " or a string of digits" : "") + ", found " +
                         a_json_type(value));
      args.push_back("--" + key + "=" + number_argument(value));
    }
  }
  return args;
}

std::string as_option_keys(const std::string& message, const std::vector<OptionKey>& keys) {
  std::string out;
  for (size_t at = 0; at < message.size();) {
    const size_t dashes = message.find("--", at);
    if (dashes == std::string::npos) return out + message.substr(at);
    out += message.substr(at, dashes - at);
    // the longest key whose flag begins here and ends at a character that cannot continue a flag's name; a flag
    // where a message names one, at its start or after a space or '(', not inside a value or a path it quotes
    // ('--threads', /tmp/a--seed.yaml)
    const bool named_here = dashes == 0 || message[dashes - 1] == ' ' || message[dashes - 1] == '(';
    const char* named = nullptr;
    for (const OptionKey& k : keys) {
      const size_t n = std::char_traits<char>::length(k.name), end = dashes + 2 + n;
      // (the name first: `end` is within the message only where it matched; message[end] past the end was read, an
      // AddressSanitizer run found)
      if (!named_here || message.compare(dashes + 2, n, k.name) != 0) continue;
      const bool whole = end == message.size() || !(std::isalnum(static_cast<unsigned char>(message[end])) || message[end] == '-');
      if (whole && (!named || n > std::char_traits<char>::length(named))) named = k.name;
    }
    if (named) {
      out += named;
      at = dashes + 2 + std::char_traits<char>::length(named);
    } else {
      out += "--";
      at = dashes + 2;
    }
  }
  return out;
}

}  // namespace evoik::cli
