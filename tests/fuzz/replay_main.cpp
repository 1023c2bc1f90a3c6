// The fuzz targets without libFuzzer, for the ordinary (GCC, sanitized)
// build and ctest: runs every file of a corpus directory, then a bounded
// number of seeded mutations of them, through LLVMFuzzerTestOneInput. The
// same seed gives the same inputs, so a failure here reproduces.
//
//   <target>_replay CORPUS_DIR [MUTATIONS (20000)] [SEED (1)]
//
// Each input is passed in a buffer of exactly its size, as libFuzzer does,
// so AddressSanitizer reports any read past the end.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
// Defined by a target that mutates smarter than bytes (both of ours do).
extern "C" __attribute__((weak)) size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size,
                                                                size_t max_size, unsigned int seed);

namespace {

using Input = std::vector<std::uint8_t>;

std::minstd_rand& rng() {
  static std::minstd_rand r(1);
  return r;
}

std::size_t below(std::size_t n) {
  return n == 0 ? 0 : static_cast<std::size_t>(rng()()) % n;
}

void run(const Input& input) {
  // new[] of exactly the size (at least one byte, so the pointer is valid).
  const std::unique_ptr<std::uint8_t[]> exact(
      new std::uint8_t[std::max<std::size_t>(input.size(), 1)]);
  std::copy(input.begin(), input.end(), exact.get());
  LLVMFuzzerTestOneInput(exact.get(), input.size());
}

Input read_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return Input(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace

// A small byte-level mutator standing in for libFuzzer's: flips, random and
// boundary bytes, boundary doubles, inserts, erases, truncation, and
// repeats of a range (which makes duplicate datagrams in a stream).
extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size) {
  static constexpr std::uint8_t kBytes[] = {0x00, 0x01, 0x02, 0x03, 0x04, 0x7F, 0x80, 0xFE, 0xFF};
  static constexpr std::uint64_t kDoubles[] = {
      0x7FF8000000000000u,  // NaN
      0x7FF0000000000000u,  // +inf
      0xFFF0000000000000u,  // -inf
      0x8000000000000000u,  // -0.0
      0x0000000000000001u,  // smallest denormal
      0x4024000000000000u,  // 10.0, the longest valve period
      0x4024000000000001u,  // just above it
      0x412E848000000000u,  // 1e6, the largest wrench component
      0xC12E848000000001u,  // just beyond -1e6
  };
  const int rounds = 1 + static_cast<int>(below(3));
  for (int i = 0; i < rounds; ++i) {
    switch (below(9)) {
      case 0:
        if (size > 0) data[below(size)] ^= static_cast<std::uint8_t>(1u << below(8));
        break;
      case 1:
        if (size > 0) data[below(size)] = static_cast<std::uint8_t>(rng()());
        break;
      case 2:
        if (size > 0) data[below(size)] = kBytes[below(std::size(kBytes))];
        break;
      case 3:
        if (size >= 8) {
          const std::size_t at = below(size - 7);
          const std::uint64_t v = kDoubles[below(std::size(kDoubles))];
          for (std::size_t b = 0; b < 8; ++b)
            data[at + b] = static_cast<std::uint8_t>(v >> (8 * b));
        }
        break;
      case 4:
        if (size < max_size) {
          const std::size_t at = below(size + 1);
          std::copy_backward(data + at, data + size, data + size + 1);
          data[at] = static_cast<std::uint8_t>(rng()());
          ++size;
        }
        break;
      case 5:
        if (size > 0) {
          const std::size_t at = below(size);
          const std::size_t n = 1 + below(std::min<std::size_t>(size - at, 16));
          std::copy(data + at + n, data + size, data + at);
          size -= n;
        }
        break;
      case 6:
        size = below(size + 1);
        break;
      case 7:
        if (size > 0) {
          const std::size_t at = below(size);
          const std::size_t n = std::min(1 + below(size - at), max_size - size);
          std::copy_backward(data + at, data + size, data + size + n);  // open a gap of n
          std::copy(data + at + n, data + at + 2 * n, data + at);       // fill it with a copy
          size += n;
        }
        break;
      default:  // a small integer field (sequence, step, count) nudged by one
        if (size >= 4) {
          const std::size_t at = below(size - 3);
          data[at] = static_cast<std::uint8_t>(data[at] + (below(2) ? 1 : 0xFF));
        }
        break;
    }
  }
  return size;
}

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [MUTATIONS] [SEED]\n", argv[0]);
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    const unsigned long mutations = argc > 2 ? std::stoul(argv[2]) : 20000;
    const unsigned long seed = argc > 3 ? std::stoul(argv[3]) : 1;
    rng().seed(static_cast<std::minstd_rand::result_type>(seed));

    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());  // the order must not depend on the file system
    if (files.empty()) {
      std::fprintf(stderr, "%s: no corpus files in '%s'\n", argv[0], dir.c_str());
      return 2;
    }
    std::vector<Input> corpus;
    std::size_t largest = 0;
    for (const auto& p : files) {
      corpus.push_back(read_file(p));
      largest = std::max(largest, corpus.back().size());
      run(corpus.back());
    }
    const std::size_t max_size = std::max<std::size_t>(4096, 2 * largest);
    Input buf;
    for (unsigned long i = 0; i < mutations; ++i) {
      const Input& base = corpus[below(corpus.size())];
      buf.assign(max_size, 0);
      std::copy(base.begin(), base.end(), buf.begin());
      const auto mutation_seed = static_cast<unsigned int>(rng()());
      const std::size_t size =
          LLVMFuzzerCustomMutator != nullptr
              ? LLVMFuzzerCustomMutator(buf.data(), base.size(), max_size, mutation_seed)
              : LLVMFuzzerMutate(buf.data(), base.size(), max_size);
      buf.resize(size);
      run(buf);
    }
    std::printf("%s: %zu corpus files and %lu mutations (seed %lu) passed\n", argv[0], files.size(),
                mutations, seed);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 2;
  }
}
