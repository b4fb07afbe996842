#pragma once
// The library's own (not installed): a string stream for messages and text.
#include <locale>
#include <sstream>

namespace evoik::detail {

/// An ostringstream in the "C" locale whatever the host program's global C++
/// locale: a host's std::locale::global with a decimal comma wrote "1,25" and
/// "20.000,5" into messages beside numbers read the "C" way.
class TextStream : public std::ostringstream {
 public:
  TextStream() { imbue(std::locale::classic()); }
};

}  // namespace evoik::detail
