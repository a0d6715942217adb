// Replays fuzz inputs without libFuzzer: `cgakin_fuzz_replay <target> <dir>...`
// runs the target's function on every file of the directories (the seed corpus
// and the regressions: every crash the fuzzer found).  ctest runs it for each
// target; a crash or an undocumented exception fails the test.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

int cgakin_fuzz_urdf(const std::uint8_t*, std::size_t);
int cgakin_fuzz_calibration(const std::uint8_t*, std::size_t);
int cgakin_fuzz_camera_info(const std::uint8_t*, std::size_t);

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s urdf|calibration|camera_info <dir>...\n", argv[0]);
    return 2;
  }
  int (*f)(const std::uint8_t*, std::size_t) = nullptr;
  if (!std::strcmp(argv[1], "urdf")) f = cgakin_fuzz_urdf;
  if (!std::strcmp(argv[1], "calibration")) f = cgakin_fuzz_calibration;
  if (!std::strcmp(argv[1], "camera_info")) f = cgakin_fuzz_camera_info;
  if (!f) {
    std::fprintf(stderr, "unknown target '%s'\n", argv[1]);
    return 2;
  }
  int files = 0;
  for (int a = 2; a < argc; ++a) {
    if (!std::filesystem::is_directory(argv[a])) continue;
    for (const auto& e : std::filesystem::directory_iterator(argv[a])) {
      if (!e.is_regular_file() || e.path().filename().string()[0] == '.') continue;
      std::ifstream in(e.path(), std::ios::binary);
      std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      f(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++files;
    }
  }
  std::printf("%s: replayed %d inputs\n", argv[1], files);
  return files > 0 ? 0 : 1;  // an empty corpus is a broken set-up
}
