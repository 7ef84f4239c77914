// fuzz_seeds DIR: writes every target's seeds (fuzz_targets.hpp, seeds) to
// DIR/<target>/seed-<n>, the start of each corpus (scripts/fuzz --seed).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "fuzz_targets.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds DIR\n");
    return 2;
  }
  for (const std::string& name : kestrel_fuzz::targetNames()) {
    const std::filesystem::path dir = std::filesystem::path(argv[1]) / name;
    std::filesystem::create_directories(dir);
    int n = 0;
    for (const auto& seed : kestrel_fuzz::seeds(name, KESTREL_CONFIG_DIR)) {
      std::ofstream(dir / ("seed-" + std::to_string(n++)), std::ios::binary)
          .write(reinterpret_cast<const char*>(seed.data()), static_cast<std::streamsize>(seed.size()));
    }
    std::printf("%s: %d seeds\n", name.c_str(), n);
  }
  return 0;
}
