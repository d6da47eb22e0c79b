// Replays a libFuzzer harness's corpus without libFuzzer (the gcc release
// build's ctest: fuzz.replay.<harness>): the empty input first, as libFuzzer
// does, then every regular file under the directories and files given, in
// path order. A harness signals a broken contract by aborting, so the test
// fails on the first input that crashes; the input's path is printed first.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path argument(argv[i]);
    if (std::filesystem::is_directory(argument)) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(argument)) {
        if (entry.is_regular_file() && entry.path().filename() != "README.md") inputs.push_back(entry.path());
      }
    } else if (std::filesystem::is_regular_file(argument)) {
      inputs.push_back(argument);
    } else {
      std::cerr << "fuzz replay: no such file or directory: " << argument << "\n";
      return 64;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  const std::uint8_t nothing = 0;
  std::cout << "fuzz replay: (empty input)" << std::endl;
  LLVMFuzzerTestOneInput(&nothing, 0);
  for (const std::filesystem::path& input : inputs) {
    std::cout << "fuzz replay: " << input.string() << std::endl;
    std::ifstream file(input, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::cout << "fuzz replay: " << inputs.size() + 1 << " inputs, no crash" << std::endl;
  return 0;
}
