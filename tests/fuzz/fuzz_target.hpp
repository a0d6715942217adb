// The three fuzz targets share this: CGAKIN_FUZZ_TARGET(name) defines
// int cgakin_fuzz_<name>(const uint8_t*, size_t); built with -DCGAKIN_LIBFUZZER
// (clang, make fuzz) it is also libFuzzer's LLVMFuzzerTestOneInput, without it
// the replay executable (tests/fuzz/replay.cpp, built by the normal compiler and
// run by ctest) calls it on every file of the corpus and of the regressions.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#ifdef CGAKIN_LIBFUZZER
#define CGAKIN_FUZZ_ENTRY(name)                                                          \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {  \
    return cgakin_fuzz_##name(data, size);                                               \
  }
#else
#define CGAKIN_FUZZ_ENTRY(name)
#endif

#define CGAKIN_FUZZ_TARGET(name)                                        \
  int cgakin_fuzz_##name(const std::uint8_t* data, std::size_t size);  \
  CGAKIN_FUZZ_ENTRY(name)                                               \
  int cgakin_fuzz_##name(const std::uint8_t* data, std::size_t size)

namespace cgakin::fuzz {

/// The bytes in a fresh temporary file with the given suffix (the loaders read
/// files and pick the format by the extension); removed by the destructor.
class TempFile {
 public:
  TempFile(const std::uint8_t* data, std::size_t size, const char* suffix) {
    const char* dir = std::getenv("TMPDIR");
    std::string tmpl = std::string(dir && *dir ? dir : "/tmp") + "/cgakin_fuzz_XXXXXX" + suffix;
    const int fd = mkstemps(tmpl.data(), static_cast<int>(std::char_traits<char>::length(suffix)));
    if (fd < 0) throw std::runtime_error("cannot create a temporary file");
    for (std::size_t done = 0; done < size;) {
      const ssize_t w = write(fd, data + done, size - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    close(fd);
    path_ = tmpl;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
};

}  // namespace cgakin::fuzz
