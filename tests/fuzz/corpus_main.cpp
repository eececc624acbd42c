// Runs a fuzz harness over files instead of under libFuzzer: the committed corpus and the
// inputs that once crashed are replayed in the normal test run (every compiler), so a
// finding stays fixed. Arguments: files or folders of inputs.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::size_t inputs = 0;
  auto run = [&](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++inputs;
  };
  for (int i = 1; i < argc; ++i) {
    const fs::path arg(argv[i]);
    if (fs::is_directory(arg)) {
      for (const auto& entry : fs::recursive_directory_iterator(arg)) {
        // Dot files (.gitkeep) hold folders in git, not inputs.
        if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') {
          run(entry.path());
        }
      }
    } else if (fs::exists(arg)) {
      run(arg);
    }  // a folder that does not exist holds nothing yet (no crash found)
  }
  std::printf("%zu inputs ran without a finding\n", inputs);
  return 0;
}
