// Links only against the installed dpb::pool_files: writes a pool to an .npz, reads it back, and
// exits 0 when every feature and pair came back.
#include <dpb/io/pool_file.hpp>

#include <cstdio>
#include <filesystem>
#include <random>

int main() {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd phi(4, 100);
  for (auto& x : phi.reshaped()) x = normal(rng);
  const dpb::pair_pool pool = dpb::pair_pool::halves(phi);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "dpb_pool_consumer.npz";
  dpb::io::write_pool_file(file, pool, {.compress = true});
  const dpb::pair_pool back = dpb::io::read_pool_file(file, {.dim = 4});
  std::filesystem::remove(file);
  const bool same = back.features() == pool.features() && back.pairs() == pool.pairs();
  std::printf("pool_consumer: K = %ld pairs read back %s\n", static_cast<long>(back.size()), same ? "exactly" : "WRONG");
  return same ? 0 : 1;
}
