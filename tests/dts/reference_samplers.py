#!/usr/bin/env python3
"""Independent reference for the dts scheduler's samplers (plugins/schedulers/dts/dts.hpp).

Reimplements std::mt19937_64 (the C++ standard fixes its output) and the four samplers in plain
Python floats (IEEE binary64, the same libm log/pow as C on the same machine), then prints the
draws that test_dts_belief.cpp pins in "The samplers reproduce a pinned stream". If the C++
samplers change, rerun this and update both together:

    python3 tests/dts/reference_samplers.py
"""
import math

MASK = (1 << 64) - 1


class MT19937_64:
    n, m = 312, 156

    def __init__(self, seed):
        self.mt = [0] * self.n
        self.mt[0] = seed & MASK
        for i in range(1, self.n):
            prev = self.mt[i - 1]
            self.mt[i] = (6364136223846793005 * (prev ^ (prev >> 62)) + i) & MASK
        self.index = self.n

    def _twist(self):
        upper, lower = 0xFFFFFFFF80000000, 0x7FFFFFFF
        for i in range(self.n):
            x = (self.mt[i] & upper) | (self.mt[(i + 1) % self.n] & lower)
            xa = x >> 1
            if x & 1:
                xa ^= 0xB5026F5AA96619E9
            self.mt[i] = self.mt[(i + self.m) % self.n] ^ xa
        self.index = 0

    def __call__(self):
        if self.index >= self.n:
            self._twist()
        y = self.mt[self.index]
        self.index += 1
        y ^= (y >> 29) & 0x5555555555555555
        y ^= (y << 17) & 0x71D67FFFEDA60000
        y ^= (y << 37) & 0xFFF7EEE000000000
        y ^= y >> 43
        return y & MASK


def uniform01(rng):
    return float(rng() >> 11) * 2.0**-53


def normal(rng):
    while True:
        u = 2.0 * uniform01(rng) - 1.0
        v = 2.0 * uniform01(rng) - 1.0
        s = u * u + v * v
        if not (s >= 1.0 or s == 0.0):
            return u * math.sqrt(-2.0 * math.log(s) / s)


def gamma(rng, shape):
    if not shape > 0.0:
        return 0.0
    if shape < 1.0:
        g = gamma(rng, shape + 1.0)
        return g * math.pow(uniform01(rng), 1.0 / shape)
    d = shape - 1.0 / 3.0
    c = 1.0 / math.sqrt(9.0 * d)
    while True:
        while True:
            x = normal(rng)
            v = 1.0 + c * x
            if not v <= 0.0:
                break
        v = v * v * v
        u = uniform01(rng)
        x2 = x * x
        if u < 1.0 - 0.0331 * x2 * x2:
            return d * v
        if (u > 0.0 and math.log(u) < 0.5 * x2 + d * (1.0 - v + math.log(v))) or u == 0.0:
            return d * v


def beta(rng, a, b):
    x = gamma(rng, a)
    y = gamma(rng, b)
    s = x + y
    return x / s if s > 0.0 else 0.5


def main():
    # The standard's own check of std::mt19937_64 (the 10000th output of the default seed), and
    # the first two outputs, since one output can agree by luck when a mask bit is wrong.
    rng = MT19937_64(5489)
    outputs = [rng() for _ in range(10000)]
    assert outputs[:2] == [14514284786278117030, 4620546740167642908], outputs[:2]
    assert outputs[9999] == 9981545732273789042
    rng = MT19937_64(2024)
    print("gamma(2.5):", *(repr(gamma(rng, 2.5)) for _ in range(3)))
    print("gamma(0.3):", *(repr(gamma(rng, 0.3)) for _ in range(3)))
    print("beta(1.875, 1.125):", *(repr(beta(rng, 1.875, 1.125)) for _ in range(3)))


if __name__ == "__main__":
    main()
