#pragma once
// Solver flags given as a JSON object (the C interface's options, a serve
// request's "options"): each key a flag's name without its dashes, each
// value as the flag takes it, turned into the "--key=value" arguments the
// CLI's own SolverFlags parse, so that names, defaults, ranges and messages
// are the CLI's. Values are type-checked here first (no empty strings, which
// a command line's tokens could not carry).
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace evoik::cli {

/// How a key's JSON value is written as its flag's argument.
enum class OptionKind {
  Text,    ///< a string
  Number,  ///< a number (an integral double such as 1000.0 as 1000)
  Flag,    ///< true or false: the flag given or not
  Seed,    ///< a number or a string of digits
  Device,  ///< an index or a name substring
};
struct OptionKey {
  const char* name;  ///< the flag's name without "--"
  OptionKind kind;
};

/// The arguments of `j`'s keys, in the order given ("--tol-pos=0.01",
/// "--nearest"). A key not among `keys` throws InputError "WHAT: expected one
/// of K1, K2, ..., found key "x"" and what `hint` (if given) says of it; a
/// value of the wrong type "WHAT: KEY: expected a number, found a string".
std::vector<std::string> option_arguments(const nlohmann::json& j, const std::vector<OptionKey>& keys, const std::string& what,
                                          const std::function<std::string(const std::string& key)>& hint = {});

/// `message` with each of `keys`' flags named as its key ("--tol-pos: expected ..." as "tol-pos: expected ...",
/// "(give --parents too)" as "(give parents too)"), for the users of an options object, who give keys, not
/// flags. Other flags (a server's own, given when it starts) keep their dashes.
std::string as_option_keys(const std::string& message, const std::vector<OptionKey>& keys);

}  // namespace evoik::cli
