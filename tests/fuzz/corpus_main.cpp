// The corpus driver: evoik_fuzz_corpus NAME DIR runs every file of DIR (the
// committed inputs of harness NAME, tests/fuzz/corpus/NAME/: seeds, and the
// inputs of the findings fixed) through the harness, in the normal build
// without libFuzzer (ctest fuzz.corpus.NAME). A finding aborts, naming the
// input (fuzz_target.hpp); an exception out of a harness is one too.
#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <typeinfo>
#include <vector>

#include "fuzz_target.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using evoik::fuzz::harnesses;
  if (argc != 3 || !harnesses().count(argv[1])) {
    std::cerr << "usage: evoik_fuzz_corpus NAME DIR, NAME one of:";
    for (const auto& [name, h] : harnesses()) std::cerr << " " << name;
    std::cerr << "\n";
    return 2;
  }
  const evoik::fuzz::Harness harness = harnesses()[argv[1]];
  std::vector<fs::path> inputs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(argv[2], ec))
    if (e.is_regular_file()) inputs.push_back(e.path());
  if (ec || inputs.empty()) {
    std::cerr << "evoik_fuzz_corpus: " << argv[2] << ": expected a folder of inputs, found " << (ec ? ec.message() : "none") << "\n";
    return 2;
  }
  std::sort(inputs.begin(), inputs.end());
  for (const fs::path& p : inputs) {
    std::ifstream f(p, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (!f.good() && !f.eof()) {
      std::cerr << "evoik_fuzz_corpus: " << p.string() << ": read failed\n";
      return 2;
    }
    evoik::fuzz::current_input() = p.string();
    try {
      harness(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
    } catch (const std::exception& e) {
      evoik::fuzz::finding(std::string("an exception out of the harness (") + typeid(e).name() + "): " + e.what());
    }
  }
  std::cout << argv[1] << ": " << inputs.size() << " inputs run\n";
  return 0;
}
