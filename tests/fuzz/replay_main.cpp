// Replays fuzz inputs without libFuzzer: every file named on the command line (or every regular
// file in a folder named there) goes through the fuzz target's LLVMFuzzerTestOneInput, as
// libFuzzer does when given files. Linked with a fuzz_*.cpp, this turns the corpus into
// regression tests in any build (gcc, no -fsanitize=fuzzer); a crash, a sanitizer report or a
// trap in the target fails the run.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

/// The files to replay for one argument: the file itself, or a folder's regular files in name
/// order (so runs are reproducible).
bool collect(const fs::path& arg, std::vector<fs::path>& files) {
  std::error_code ec;
  if (fs::is_directory(arg, ec)) {
    std::vector<fs::path> inFolder;
    for (const fs::directory_entry& entry : fs::directory_iterator(arg, ec))
      if (entry.is_regular_file(ec)) inFolder.push_back(entry.path());
    if (ec) {
      std::cerr << "replay: cannot list " << arg << ": " << ec.message() << '\n';
      return false;
    }
    std::sort(inFolder.begin(), inFolder.end());
    files.insert(files.end(), inFolder.begin(), inFolder.end());
    return true;
  }
  if (!fs::is_regular_file(arg, ec)) {
    std::cerr << "replay: " << arg << " is not a file or folder\n";
    return false;
  }
  files.push_back(arg);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " FILE_OR_FOLDER...\n";
    return 2;
  }
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i)
    if (!collect(argv[i], files)) return 2;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    if (in.bad()) {
      std::cerr << "replay: cannot read " << file << '\n';
      return 2;
    }
    // libFuzzer never passes a null pointer, also for an empty input.
    static const std::uint8_t empty = 0;
    const auto* data = bytes.empty() ? &empty : reinterpret_cast<const std::uint8_t*>(bytes.data());
    LLVMFuzzerTestOneInput(data, bytes.size());
    std::cout << "replayed " << file.string() << " (" << bytes.size() << " bytes)\n";
  }
  return 0;
}
