// Robot description files: YAML -> RobotModel, strictly validated.
#include "evoik/robot_file.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include "evoik/detail/decimal.hpp"
#include "evoik/detail/embedded.hpp"
#include "evoik/errors.hpp"
#include "evoik/pose.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik {
namespace detail {
const std::vector<EmbeddedFile>& embedded_robots();  // generated from host/robots/*.yaml
}

namespace {

// The largest magnitudes a file may give (robot_model.hpp), checked here in the
// file's own units so that the message can name the line.
constexpr double kMaxLengthMetres = kMaxLength;
constexpr double kMaxAngleRadians = kMaxAngle;

/// A length or an angle in the file's declared unit.
struct Quantity {
  Quantity(double max_si, const char* si_unit, double si_per_unit, const std::string& unit)
      : si_per_unit(si_per_unit), max_si(max_si), si_unit(si_unit), unit(si_per_unit == 1.0 ? "" : unit) {
    // The largest magnitude whose value in SI (times si_per_unit, as the file's values are converted) is
    // within max_si, so that what passes here passes RobotModel's check of the SI value: max_si /
    // si_per_unit is not that (1e6 rad / (pi / 180) is 57295779.513082325 deg, 1000000.0000000001 rad).
    max_declared = max_si / si_per_unit;
    while (max_declared * si_per_unit > max_si) max_declared = std::nextafter(max_declared, 0.0);
    while (std::nextafter(max_declared, HUGE_VAL) * si_per_unit <= max_si) max_declared = std::nextafter(max_declared, HUGE_VAL);
  }
  double si_per_unit;   // metres or radians per declared unit
  double max_si;        // the largest magnitude in SI (kMaxLength m, kMaxAngle rad)
  double max_declared;  // the largest magnitude in the declared unit
  std::string si_unit, unit;  // "m", "mm" ("" where the file's unit is SI's)

  /// "1e+06 m (1e+09 mm)" for a message saying that v is past the bound: the
  /// bound in the declared unit to as many digits as tell it from v (at 6,
  /// 57295779.5130823 and 57295779.51308232 both read 5.72958e+07).
  std::string bound(double v) const {
    detail::TextStream s;
    s << max_si << " " << si_unit;
    if (unit.empty()) return s.str();
    s << " (" << std::setprecision(digits_apart(max_declared, std::abs(v))) << max_declared << " " << unit << ")";
    return s.str();
  }
};

const char* const kRobotRequired = "name, convention, units, joints";
const char* const kUnitsRequired = "length, angle";
const char* const kJointRequired = "type, a, alpha, d, theta";

/// A tag as written: !!int for tag:yaml.org,2002:int (messages printed the URI yaml-cpp resolves it to).
std::string tag_text(const std::string& tag) {
  const std::string core = "tag:yaml.org,2002:";
  return tag.rfind(core, 0) == 0 ? "!!" + tag.substr(core.size()) : printable(tag);
}

class Parser {
 public:
  explicit Parser(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    // A null value ("key:" with nothing after it) carries the mark of whatever
    // follows it; report the line of its key instead.
    if (at.IsDefined() && at.IsNull())
      for (const auto& [node, line] : null_value_lines_)
        if (node.is(at)) fail_line(line, what);
    fail_line(at.Mark().line >= 0 ? at.Mark().line + 1 : 1, what);
  }
  [[noreturn]] void fail_line(int line, const std::string& what) const {
    throw InputError(origin_ + ":" + std::to_string(line) + ": " + what);
  }

  static std::string describe(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Null: return "nothing";
      case YAML::NodeType::Scalar: return "'" + printable(n.Scalar()) + "'";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Map: return "a mapping";
      default: return "an undefined value";
    }
  }

  /// The line where `doc` starts: its mark, or the last document marker ("---"
  /// or "...") at or before it (an empty document's mark is where the next one,
  /// or the text, ends).
  static int document_start_line(const std::string& content, const YAML::Node& doc) {
    const int mark = doc.Mark().line >= 0 ? doc.Mark().line + 1 : 1;
    int line = 1, found = mark;
    for (size_t at = 0; at < content.size() && line <= mark; ++line) {
      const bool marker = (content.compare(at, 3, "---") == 0 || content.compare(at, 3, "...") == 0) &&
                          (at + 3 == content.size() || std::isspace(static_cast<unsigned char>(content[at + 3])));
      if (marker) found = line;
      const size_t nl = content.find('\n', at);
      if (nl == std::string::npos) break;
      at = nl + 1;
    }
    return found;
  }

  /// yaml-cpp (0.7) reads a ',' where a node may begin outside [ ] and { } (",", "- 1\n,") as an empty document
  /// that consumes nothing, for ever: YAML::LoadAll's list of documents grew without end (a robot file of one
  /// comma took all memory). Reads the documents' events, and fails where a document begins where the one
  /// before it did.
  void check_progress(const std::string& content) const {
    struct DocumentStarts : YAML::EventHandler {
      std::vector<YAML::Mark> starts;
      void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
      void OnDocumentEnd() override {}
      void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
      void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
      void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
      void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
      void OnSequenceEnd() override {}
      void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
      void OnMapEnd() override {}
    } documents;
    std::istringstream in(content);
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(documents)) {
      const std::vector<YAML::Mark>& m = documents.starts;
      if (m.size() < 2 || m[m.size() - 1].pos != m[m.size() - 2].pos) continue;
      const YAML::Mark& at = m.back();
      const bool known = at.pos >= 0 && static_cast<size_t>(at.pos) < content.size();  // (the byte there, for UTF-8 text)
      fail_line(at.line + 1, "expected valid YAML, found a syntax error: " +
                                 (known ? "'" + printable(content.substr(static_cast<size_t>(at.pos), 1)) + "'" : std::string("a token")) +
                                 " where a value was expected");
    }
  }

  /// " (line N is indented with a tab: YAML indents with spaces)" for the
  /// first such line up to `line` (yaml-cpp says "illegal map value"), else "".
  static std::string tab_hint(const std::string& content, int line) {
    size_t at = 0;
    for (int n = 1; n <= line && at < content.size(); ++n) {
      const size_t end = std::min(content.find('\n', at), content.size());
      const size_t text = content.find_first_not_of(" \t", at);
      if (text != std::string::npos && text < end && content[text] != '#' && content[text] != '\r' &&
          content.find('\t', at) < text)
        return " (line " + std::to_string(n) + " is indented with a tab: YAML indents with spaces)";
      at = end + 1;
    }
    return {};
  }

  /// Where yaml-cpp's "illegal map value" is a key too long for it: an
  /// implicit key (key: value) ends within 1024 characters of where it begins
  /// (YAML 1.2's limit), and a longer one was told only that the ':' is
  /// illegal. Said only where the file with that key shortened parses.
  std::string long_key_hint(const std::string& content, int line, const std::string& msg) const {
    if (msg != "illegal map value") return {};
    size_t at = 0;
    for (int n = 1; n < line && at < content.size(); ++n) at = std::min(content.find('\n', at), content.size()) + 1;
    const size_t end = std::min(content.find('\n', at), content.size());
    const size_t key = content.find_first_not_of(" -", at);  // (a list item's key too: "- name: ...")
    size_t colon = key;
    while (colon < end && !(content[colon] == ':' && (colon + 1 == end || content[colon + 1] == ' ' || content[colon + 1] == '\t' ||
                                                      content[colon + 1] == '\r')))
      ++colon;
    if (key >= end || colon >= end || colon - key <= 1024) return {};
    std::string shortened = content;
    shortened.replace(key, colon - key, "k");
    try {
      check_progress(shortened);  // (the rest of the file, past where the parser stopped, is read now: LoadAll could not end)
      (void)YAML::LoadAll(shortened);
    } catch (const YAML::Exception&) {
      return {};  // (not the key's length, or not that alone)
    } catch (const InputError&) {
      return {};
    }
    return " (a key of " + std::to_string(colon - key) + " characters: YAML's keys written key: value end within 1024)";
  }

  void expect_map(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) fail(n, "expected " + what + " as a mapping, found " + describe(n));
  }

  void check_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                  const std::string& where) {
    std::map<std::string, int> seen;  // key -> line
    for (const auto& kv : map) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      const int line = kv.first.Mark().line + 1;
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, "expected a key in " + where + " (one of: " + list + "), found " + describe(kv.first) +
                           (kv.first.IsScalar() ? "" : " as a key"));
      }
      // yaml-cpp keeps duplicate keys and lookups see only the first: reject them.
      if (!seen.emplace(key, line).second)
        fail(kv.first, "expected each key once in " + where + ", found '" + printable(key) + "' again (first on line " +
                           std::to_string(seen[key]) + ")");
      if (kv.second.IsNull()) null_value_lines_.emplace_back(kv.second, line);
      if (kv.second.IsScalar()) check_quote_closes(kv.second);
    }
  }

  /// yaml-cpp reads a quote that is never closed to the end of the file: name: "puma swallowed the keys after
  /// it, and the message was "expected field 'convention' ..., found none". No value in a robot file spans
  /// lines, so a quoted one must close on the line where it opens.
  void check_quote_closes(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    // yaml-cpp's marks count the characters it read: not a UTF-8 byte order mark's 3 bytes, and not a UTF-16
    // file's bytes at all (there the check is not made)
    if (wide_ || m.pos < 0) return;
    size_t at = static_cast<size_t>(m.pos) + (content_.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0);
    const size_t end = std::min(content_.find('\n', std::min(at, content_.size())), content_.size());
    // the value's first character after its anchor or tag (&a "x, !!str "x), if any
    while (at < end && (content_[at] == '&' || content_[at] == '!')) {
      while (at < end && content_[at] != ' ' && content_[at] != '\t') ++at;
      while (at < end && (content_[at] == ' ' || content_[at] == '\t')) ++at;
    }
    if (at >= end) return;
    const char quote = content_[at];
    if (quote != '"' && quote != '\'') return;
    for (size_t i = at + 1; i < end; ++i) {
      if (quote == '"' && content_[i] == '\\') ++i;                                          // \" within "..."
      else if (quote == '\'' && content_[i] == '\'' && i + 1 < end && content_[i + 1] == '\'') ++i;  // '' within '...'
      else if (content_[i] == quote) return;
    }
    fail_line(m.line + 1, std::string("expected the closing quote (") + quote +
                              ") on the line where the quoted text starts, found none (no value in a robot file spans lines)");
  }

  /// The line (from 1) of content_'s byte at `offset`.
  int line_at(size_t offset) const {
    return 1 + static_cast<int>(std::count(content_.begin(), content_.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
  }

  /// map[key], which must be there; `required` lists all of where's required keys.
  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& where,
                     const std::string& required) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, "expected field '" + key + "' in " + where + " (" + required + " are required), found none");
    return n;
  }

  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, "expected a number for " + what + ", found " + describe(n));
    const std::string& s = n.Scalar();
    // a quoted or tagged scalar is text, not a number ("100", !!str 100); plain, !!int or !!float are numbers.
    // First: the quotes are what to mend, whatever they hold ("1e400" was told it overflows, ".nan" not finite)
    const std::string& tag = n.Tag();
    if (tag != "?" && tag != "tag:yaml.org,2002:int" && tag != "tag:yaml.org,2002:float")
      fail(n, "expected a number for " + what + ", found " + (tag == "!" ? "the quoted text '" : "a scalar tagged " + tag_text(tag) + ": '") +
                  printable(s) + "'");
    // YAML's own spellings of infinity and not-a-number, and strtod's (inf, nan, in any case)
    static const std::set<std::string> yaml_non_finite = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF",
                                                          "-.inf", "-.Inf", "-.INF", ".nan", ".NaN", ".NAN"};
    const detail::DecimalRead r = detail::read_decimal(s);
    if (yaml_non_finite.count(s) || r.status == detail::DecimalStatus::NonFinite)
      fail(n, "expected a finite number for " + what + ", found '" + printable(s) + "'");
    if (r.status == detail::DecimalStatus::Overflow)
      fail(n, "expected a number within a double's range (about 1.8e308 in magnitude) for " + what + ", found '" + printable(s) + "'");
    // a literal that is not zero read as 0 (1e-400): not the number written, silently
    if (r.status == detail::DecimalStatus::Underflow)
      fail(n, "expected a number a double holds for " + what + ", found '" + printable(s) + "', which underflows to 0 (write 0 for zero)");
    // decimal only (0x10, 1_000, 1,5: what YAML 1.1 or strtod read otherwise)
    if (r.status != detail::DecimalStatus::Number) fail(n, "expected a number for " + what + ", found '" + printable(s) + "'");
    const double v = r.value;
    // !!int says whole: 1.5 or 1e-3 tagged so is a mistake, not a number to read as it is
    if (tag == "tag:yaml.org,2002:int" && (s.find_first_of(".eE") != std::string::npos || v != std::trunc(v)))
      fail(n, "expected an integer for " + what + " (it is tagged !!int), found '" + printable(s) + "'");
    return v;
  }

  /// v, a number of `n` in q's declared unit, within q's bound.
  void check_bound(const YAML::Node& n, const std::string& what, double v, const Quantity& q) const {
    if (!(std::abs(v) <= q.max_declared)) fail(n, "expected |" + what + "| <= " + q.bound(v) + ", found " + shortest_text(v));
  }
  /// A number within q's bound, converted to SI.
  double quantity(const YAML::Node& n, const std::string& what, const Quantity& q) const {
    const double v = number(n, what);
    check_bound(n, what, v, q);
    return v * q.si_per_unit;
  }

  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, "expected " + what + ", found " + describe(n));
    // plain, quoted or !!str: a number's tag on a word is a mistake (!!int revolute loaded as "revolute")
    const std::string& tag = n.Tag();
    if (tag != "?" && tag != "!" && tag != "tag:yaml.org,2002:str")
      fail(n, "expected " + what + " as text, found a scalar tagged " + tag_text(tag) + ": '" + printable(n.Scalar()) + "'");
    if (n.Scalar().find_first_not_of(" \t") == std::string::npos)
      fail(n, "expected " + what + ", found only blanks: '" + printable(n.Scalar()) + "'");
    return n.Scalar();
  }

  /// A list of `count` numbers; `item(i)` names the i-th (from 0) in messages, counted as people count ("joint 2's
  /// home", "tool xyz's z": a message said "home[1]" of joint 2).
  std::vector<double> numbers(const YAML::Node& n, const std::string& what, size_t count,
                              const std::function<std::string(size_t)>& item) const {
    const std::string numbers_for = std::to_string(count) + (count == 1 ? " number for " : " numbers for ") + what;
    if (!n.IsSequence()) fail(n, "expected a list of " + numbers_for + ", found " + describe(n));
    if (n.size() != count) fail(n, "expected " + numbers_for + ", found " + std::to_string(n.size()));
    std::vector<double> v;
    for (size_t i = 0; i < n.size(); ++i) v.push_back(number(n[i], item(i)));
    return v;
  }

  RobotModel parse(const std::string& content) {
    content_ = content;
    if (content.size() > kMaxRobotFileBytes) fail_line(1, "expected a robot file of at most 1 MiB, found more");
    if (content.find_first_not_of(" \t\r\n") == std::string::npos)
      fail_line(1, "expected a robot description, found an empty file");
    // a NUL byte in text without a UTF-16 or UTF-32 byte order mark (which yaml-cpp decodes: such a file is
    // YAML): a binary file, or UTF-16 without its mark; yaml-cpp named some other character
    const bool wide = content.rfind("\xFF\xFE", 0) == 0 || content.rfind("\xFE\xFF", 0) == 0 ||
                      content.rfind(std::string("\0\0\xFE\xFF", 4), 0) == 0;
    wide_ = wide;
    if (const size_t nul = content.find('\0'); nul != std::string::npos && !wide)
      fail_line(line_at(nul),
                "expected UTF-8 (or ASCII) text, found a NUL byte (UTF-16 without its byte order mark, or a binary file?)");
    // a carriage return alone ends a line in YAML, but yaml-cpp reads on past it ("illegal map value" on line 1
    // of a file of old Mac line ends): named, at its line (CR LF is fine)
    if (!wide)
      for (size_t cr = content.find('\r'); cr != std::string::npos; cr = content.find('\r', cr + 1))
        if (cr + 1 == content.size() || content[cr + 1] != '\n')
          fail_line(line_at(cr),
                    "expected lines that end in LF or CR LF, found a carriage return alone (old Mac line ends: convert them, "
                    "e.g. with tr '\\r' '\\n')");
    // any other byte that is not UTF-8 (Latin-1 text, a binary file without NULs): yaml-cpp took some of it
    // for characters and named a line ending or a second document instead (after the line ends: old Mac files,
    // often MacRoman too, are named for their line ends, not at byte 426 of line 1)
    if (const size_t bad = wide ? std::string::npos : first_non_utf8(content); bad != std::string::npos) {
      size_t line_start = bad == 0 ? 0 : content.rfind('\n', bad - 1) + 1;  // (npos + 1 == 0: the first line)
      if (line_start == 0 && content.rfind("\xEF\xBB\xBF", 0) == 0) line_start = 3;  // (a byte order mark is no column)
      static const char* hex = "0123456789abcdef";
      const auto c = static_cast<unsigned char>(content[bad]);
      fail_line(line_at(bad),
                std::string("expected UTF-8 (or ASCII) text, found the byte 0x") + hex[c >> 4] + hex[c & 15] + " at byte " +
                    std::to_string(bad - line_start + 1) + " of the line, which is not UTF-8 (Latin-1 or another encoding, "
                    "or a binary file?)");
    }
    // All documents: YAML::Load would read the first and silently ignore the rest.
    std::vector<YAML::Node> documents;
    try {
      check_progress(content);  // (before LoadAll, which would not end)
      documents = YAML::LoadAll(content);
    } catch (const YAML::DeepRecursion& e) {  // (its message is "bad file")
      fail_line(e.mark.line >= 0 ? e.mark.line + 1 : 1,
                "expected valid YAML, found lists or mappings nested deeper than the YAML parser takes (about 500 levels)");
    } catch (const YAML::Exception& e) {
      // (the parser's message may quote the text: "unknown escape character: " and the byte after the backslash)
      const int line = e.mark.line >= 0 ? e.mark.line + 1 : 1;
      fail_line(line, "expected valid YAML, found a syntax error: " + printable(e.msg) + tab_hint(content, line) +
                          long_key_hint(content, line, e.msg));
    }
    if (documents.size() > 1)
      fail_line(document_start_line(content, documents[1]), "expected one YAML document, found another");
    const YAML::Node root = documents.empty() ? YAML::Node() : documents[0];
    if (!root.IsMap()) fail(root, "expected a robot description as a YAML mapping, found " + describe(root));
    check_keys(root, {"name", "convention", "units", "joints", "home", "tool", "base"}, "the robot");

    const YAML::Node name_n = require(root, "name", "the robot", kRobotRequired);
    const std::string name = text(name_n, "a robot name");
    // The name goes into JSON and terminal output.
    if (const std::string why = robot_name_problem(name); !why.empty()) fail(name_n, why);

    const YAML::Node conv = require(root, "convention", "the robot", kRobotRequired);
    const std::string conv_s = text(conv, "a convention");
    DhConvention convention;
    if (conv_s == "standard") convention = DhConvention::Standard;
    else if (conv_s == "modified") convention = DhConvention::Modified;
    else fail(conv, "expected convention 'standard' or 'modified', found '" + printable(conv_s) + "'");

    const YAML::Node units_n = require(root, "units", "the robot", kRobotRequired);
    expect_map(units_n, "units");
    check_keys(units_n, {"length", "angle"}, "units");
    Units units;
    const YAML::Node len = require(units_n, "length", "units", kUnitsRequired);
    const std::string len_s = text(len, "a length unit");
    if (len_s == "mm") units.length = LengthUnit::Millimetre;
    else if (len_s == "m") units.length = LengthUnit::Metre;
    else fail(len, "expected length unit 'mm' or 'm', found '" + printable(len_s) + "'");
    const YAML::Node ang = require(units_n, "angle", "units", kUnitsRequired);
    const std::string ang_s = text(ang, "an angle unit");
    if (ang_s == "deg") units.angle = AngleUnit::Degree;
    else if (ang_s == "rad") units.angle = AngleUnit::Radian;
    else fail(ang, "expected angle unit 'deg' or 'rad', found '" + printable(ang_s) + "'");
    const double L = units.metres_per_unit(), A = units.radians_per_unit();
    const Quantity length(kMaxLengthMetres, "m", L, len_s), angle(kMaxAngleRadians, "rad", A, ang_s);

    const YAML::Node joints_n = require(root, "joints", "the robot", kRobotRequired);
    if (!joints_n.IsSequence()) fail(joints_n, "expected 'joints' as a list, found " + describe(joints_n));
    if (joints_n.size() == 0 || joints_n.size() > static_cast<size_t>(kMaxJoints))
      fail(joints_n, "expected 1 to " + std::to_string(kMaxJoints) + " joints, found " + std::to_string(joints_n.size()));
    std::vector<Joint> joints;
    for (size_t i = 0; i < joints_n.size(); ++i) {
      const YAML::Node jn = joints_n[i];
      const std::string where = "joint " + std::to_string(i + 1);
      expect_map(jn, where);
      check_keys(jn, {"type", "a", "alpha", "d", "theta", "min", "max"}, where);
      Joint j;
      const YAML::Node type = require(jn, "type", where, kJointRequired);
      const std::string type_s = text(type, "a joint type");
      if (type_s == "revolute") j.type = JointType::Revolute;
      else if (type_s == "prismatic") j.type = JointType::Prismatic;
      else fail(type, "expected joint type 'revolute' or 'prismatic', found '" + printable(type_s) + "'");
      j.a = quantity(require(jn, "a", where, kJointRequired), where + " a", length);
      j.alpha = quantity(require(jn, "alpha", where, kJointRequired), where + " alpha", angle);
      j.d = quantity(require(jn, "d", where, kJointRequired), where + " d", length);
      j.theta = quantity(require(jn, "theta", where, kJointRequired), where + " theta", angle);
      const Quantity& variable = j.type == JointType::Revolute ? angle : length;
      const bool has_min = static_cast<bool>(jn["min"]), has_max = static_cast<bool>(jn["max"]);
      if (has_min != has_max) fail(jn, "expected both 'min' and 'max' or neither in " + where + ", found only '" + std::string(has_min ? "min" : "max") + "'");
      if (has_min) {
        const double lo = number(jn["min"], where + " min"), hi = number(jn["max"], where + " max");
        check_bound(jn["min"], where + " min", lo, variable);
        check_bound(jn["max"], where + " max", hi, variable);
        if (!(lo < hi)) {
          detail::TextStream s;
          s << std::setprecision(digits_apart(lo, hi)) << "expected " << where << " min < max, found min " << lo << " >= max " << hi;
          fail(jn["min"], s.str());
        }
        j.limited = true;
        j.min = lo * variable.si_per_unit;
        j.max = hi * variable.si_per_unit;
        if (!(j.min < j.max)) {  // (min 0, max 5e-324 mm: one value in metres; the model's check named line 1)
          detail::TextStream s;
          s << std::setprecision(17) << "expected " << where << " min < max in SI units too, found min " << lo << " and max " << hi
            << (variable.unit.empty() ? "" : " " + variable.unit) << ", both " << j.min << " " << variable.si_unit;
          fail(jn["min"], s.str());
        }
      }
      joints.push_back(j);
    }

    Eigen::VectorXd home;
    const YAML::Node h = root["home"];
    if (!h)  // the default home, all zeros, must lie within the limits too
      for (size_t i = 0; i < joints.size(); ++i) {
        const Joint& j = joints[i];
        if (j.limited && (j.min - kLimitSlack > 0 || j.max + kLimitSlack < 0)) {
          const bool revolute = j.type == JointType::Revolute;
          const double unit = revolute ? A : L;
          detail::TextStream s;
          s << "expected joint " << i + 1 << "'s limits [" << j.min / unit << ", " << j.max / unit << "] ("
            << (revolute ? ang_s : len_s) << ") to contain 0, the default home; give a home: within the limits";
          fail(joints_n[i], s.str());
        }
      }
    if (h) {
      const auto joint_home = [](size_t i) { return "joint " + std::to_string(i + 1) + "'s home"; };
      const std::vector<double> v = numbers(h, "home", joints.size(), joint_home);
      home.resize(static_cast<Eigen::Index>(v.size()));
      for (size_t i = 0; i < v.size(); ++i) {
        const Joint& j = joints[i];
        check_bound(h[i], joint_home(i), v[i], j.type == JointType::Revolute ? angle : length);
        home[static_cast<Eigen::Index>(i)] = v[i] * (j.type == JointType::Revolute ? A : L);
        if (j.limited && (home[static_cast<Eigen::Index>(i)] < j.min - kLimitSlack || home[static_cast<Eigen::Index>(i)] > j.max + kLimitSlack)) {
          // the limits as written, to as many digits as tell the home from the one it passes (at 6, 90.00000001 read 90)
          const double unit = j.type == JointType::Revolute ? A : L, lo = j.min / unit, hi = j.max / unit;
          detail::TextStream s;
          s << std::setprecision(digits_past(lo, hi, v[i])) << "expected " << joint_home(i) << " within its limits ["
            << lo << ", " << hi << "], found " << v[i];
          fail(h[i], s.str());
        }
      }
    }

    // tool (flange to tool) and base (base frame to the D-H table's frame 0): xyz in the length unit, ZYX angles
    const auto transform = [&](const char* key) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      const YAML::Node t = root[key];
      if (!t) return T;
      const std::string k = key;
      expect_map(t, k);
      check_keys(t, {"xyz", "zyx"}, k);
      // either may be left out (zero, as in a URDF origin), not both: an empty mapping says nothing
      if (!t["xyz"] && !t["zyx"]) fail(t, "expected xyz or zyx (or both) in " + k + ", found neither (leave " + k + " out for none)");
      Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), zyx = Eigen::Vector3d::Zero();
      const auto coordinate = [&](size_t i) { return k + " xyz's " + "xyz"[i]; };
      const auto angle_about = [&](size_t i) { return k + " zyx's angle about " + "zyx"[i]; };
      if (t["xyz"]) {
        const auto v = numbers(t["xyz"], k + " xyz", 3, coordinate);
        for (size_t i = 0; i < 3; ++i) check_bound(t["xyz"][i], coordinate(i), v[i], length);
        xyz = Eigen::Vector3d(v[0], v[1], v[2]) * L;
      }
      if (t["zyx"]) {
        const auto v = numbers(t["zyx"], k + " zyx", 3, angle_about);
        for (size_t i = 0; i < 3; ++i) check_bound(t["zyx"][i], angle_about(i), v[i], angle);
        zyx = Eigen::Vector3d(v[0], v[1], v[2]) * A;
      }
      return pose_from_xyz_zyx(xyz, zyx);
    };
    const Eigen::Isometry3d tool = transform("tool"), base = transform("base");
    try {
      return RobotModel(name, convention, units, std::move(joints), home, tool, base);
    } catch (const InputError& e) {
      fail(root, e.what());  // not reached: the checks above cover the model's, with lines
    }
  }

 private:
  std::string origin_;
  std::string_view content_;  // the text parse() reads, for the quote check
  bool wide_ = false;          // UTF-16 or UTF-32 (with its byte order mark): marks do not index content_'s bytes
  std::vector<std::pair<YAML::Node, int>> null_value_lines_;  // null values and their keys' lines
};

}  // namespace

RobotModel parse_robot_yaml(const std::string& text, const std::string& origin) {
  return Parser(origin).parse(text);
}

RobotModel load_robot_file(const std::string& path) {
  const std::string shown = printable(path, 4096);  // messages are one line: a newline in a name is escaped
  std::error_code ec;
  // A directory opens and reads as an empty stream: say what it is.
  if (std::filesystem::is_directory(path, ec))
    throw InputError(shown + ": expected a readable robot file, found a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;  // open()'s (a loop of links, a permission, ...)
    throw InputError(shown + ": expected a readable robot file, found " + unopenable_file(path, err));
  }
  // Read at most the cap and one byte more, whatever the file is (a FIFO or a
  // device has no size to check beforehand).
  std::string text(kMaxRobotFileBytes + 1, '\0');
  in.read(&text[0], static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw InputError(shown + ": expected a readable robot file, found a read error");
  text.resize(static_cast<size_t>(in.gcount()));
  return parse_robot_yaml(text, shown);
}

std::vector<std::string> catalog_names() {
  std::vector<std::string> names;
  for (const auto& f : detail::embedded_robots()) {
    std::string n = f.name;
    const auto dot = n.rfind('.');
    names.push_back(n.substr(0, dot));
  }
  std::sort(names.begin(), names.end());
  return names;
}

const std::string& catalog_yaml(const std::string& name) {
  for (const auto& f : detail::embedded_robots())
    if (f.name == name + ".yaml") return f.contents;
  std::string list;
  for (const auto& n : catalog_names()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("expected a catalog robot (" + list + ") or a path to a robot file, found '" + printable(name) + "'");
}

RobotModel load_catalog_robot(const std::string& name) {
  return parse_robot_yaml(catalog_yaml(name), "catalog:" + name);
}

RobotModel load_robot(const std::string& spec) {
  const bool looks_like_path = spec.find('/') != std::string::npos ||
                               (spec.size() > 5 && (spec.substr(spec.size() - 5) == ".yaml")) ||
                               (spec.size() > 4 && (spec.substr(spec.size() - 4) == ".yml"));
  if (!looks_like_path) {
    for (const auto& n : catalog_names())
      if (n == spec) return load_catalog_robot(spec);
    // Whether anything has the name, rather than opening it: opening a FIFO
    // blocks until a writer comes. A link counts, whatever it leads to (a loop
    // of links is named as such, not as an unknown catalog robot).
    std::error_code ec;
    if (std::filesystem::symlink_status(spec, ec).type() == std::filesystem::file_type::not_found)
      return load_catalog_robot(spec);  // throws with the list
  }
  return load_robot_file(spec);
}

}  // namespace evoik
