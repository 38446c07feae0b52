#include "smoothing.hpp"

namespace mra::pr2arm {
namespace {

// The cost along the kept waypoints a..b (positions in `kept`).
double kept_cost(const std::vector<uint32_t>& kept, std::size_t a, std::size_t b,
                 const std::function<double(uint32_t, uint32_t)>& cost) {
  double sum = 0;
  for (std::size_t i = a; i < b; ++i) sum += cost(kept[i], kept[i + 1]);
  return sum;
}

}  // namespace

std::vector<uint32_t> shortcut(uint32_t n, const std::function<double(uint32_t, uint32_t)>& cost,
                               const std::function<bool(uint32_t, uint32_t)>& valid,
                               uint32_t attempts, std::mt19937_64& rng) {
  std::vector<uint32_t> kept(n);
  for (uint32_t i = 0; i < n; ++i) kept[i] = i;
  // A shortcut must save more than rounding: a collinear stretch costs the same either way.
  constexpr double kMinSaving = 1e-9;
  for (uint32_t t = 0; t < attempts && kept.size() > 2; ++t) {
    std::uniform_int_distribution<std::size_t> pick(0, kept.size() - 1);
    std::size_t a = pick(rng), b = pick(rng);
    if (a > b) std::swap(a, b);
    if (b < a + 2) continue;
    if (cost(kept[a], kept[b]) + kMinSaving >= kept_cost(kept, a, b, cost)) continue;
    if (!valid(kept[a], kept[b])) continue;
    kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(a) + 1,
               kept.begin() + static_cast<std::ptrdiff_t>(b));
  }
  std::vector<uint32_t> out{kept.front()};
  for (std::size_t a = 0; a + 1 < kept.size();) {
    std::size_t b = kept.size() - 1;
    for (; b > a + 1; --b)
      if (cost(kept[a], kept[b]) + kMinSaving < kept_cost(kept, a, b, cost) &&
          valid(kept[a], kept[b]))
        break;
    out.push_back(kept[b]);
    a = b;
  }
  return out;
}

}  // namespace mra::pr2arm
