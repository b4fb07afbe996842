#pragma once
// The frame of the fuzz harnesses (tests/fuzz/fuzz_*.cpp). Each defines one
// harness with
//
//   EVOIK_FUZZ_TARGET(name) { ... data, size ... }
//
// which, built with EVOIK_FUZZ_LIBFUZZER (cmake -DEVOIK_FUZZ=ON with clang:
// the binary evoik-fuzz-NAME), is libFuzzer's LLVMFuzzerTestOneInput, and
// otherwise registers the function by name for the corpus driver
// (corpus_main.cpp: ctest fuzz.corpus.NAME runs every file of
// tests/fuzz/corpus/NAME/ through it, in the normal build).
//
// A harness feeds outside input to evoik as the CLI or the C interface does.
// Bad input must end in an evoik::InputError whose message is one line
// (expect_input_error checks it); any other exception, a crash, a sanitizer
// report, a hang, or an accepted input that breaks an invariant (finding()) is
// a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>
#include <typeinfo>

#include "evoik/errors.hpp"

namespace evoik::fuzz {

/// The input being run (the corpus driver sets it, for the messages).
inline std::string& current_input() {
  static std::string name;
  return name;
}

/// A finding: says what and aborts (libFuzzer saves the input as a crash).
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "evoik fuzz: FINDING%s%s: %s\n", current_input().empty() ? "" : " in ", current_input().c_str(), what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void check(bool ok, const std::string& what) {
  if (!ok) finding(what);
}

/// The checks every InputError's message must pass: not empty, one line of
/// UTF-8 without control characters (messages show bad bytes escaped).
inline void check_message(const std::string& message) {
  check(!message.empty(), "an InputError without a message");
  check(utf8_without_controls(message), "an InputError message that is not one line of UTF-8 text: " + printable(message, 400));
}

/// Runs f(); an InputError is bad input, found and said (its message
/// checked, and `prefix`, where given, must begin it); any other exception is
/// a finding. Returns whether f() returned.
template <class F>
bool expect_input_error(F&& f, const std::string& prefix = "") {
  try {
    f();
    return true;
  } catch (const InputError& e) {
    check_message(e.what());
    check(std::string(e.what()).rfind(prefix, 0) == 0,
          "an InputError message that does not begin with '" + prefix + "': " + printable(e.what(), 400));
    return false;
  } catch (const std::exception& e) {
    finding(std::string("an exception other than evoik::InputError (") + typeid(e).name() + "): " + printable(e.what(), 400));
  } catch (...) {
    finding("an exception that is no std::exception");
  }
}

using Harness = int (*)(const std::uint8_t*, std::size_t);

/// The harnesses by name (the corpus driver's).
inline std::map<std::string, Harness>& harnesses() {
  static std::map<std::string, Harness> all;
  return all;
}

struct Register {
  Register(const char* name, Harness h) { harnesses()[name] = h; }
};

}  // namespace evoik::fuzz

#ifdef EVOIK_FUZZ_LIBFUZZER
#define EVOIK_FUZZ_REGISTER(name)                                                        \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    return evoik_fuzz_##name(data, size);                                                \
  }
#else
#define EVOIK_FUZZ_REGISTER(name) static const ::evoik::fuzz::Register evoik_fuzz_register_##name{#name, evoik_fuzz_##name};
#endif

#define EVOIK_FUZZ_TARGET(name)                                              \
  static int evoik_fuzz_##name(const std::uint8_t* data, std::size_t size); \
  EVOIK_FUZZ_REGISTER(name)                                                  \
  static int evoik_fuzz_##name(const std::uint8_t* data, std::size_t size)
