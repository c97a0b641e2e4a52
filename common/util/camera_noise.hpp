// The camera noise of the simulator, reproducible from a 64-bit key per frame: the renderer
// adds it to every byte of a frame, the recorder regenerates it from the key the frame
// sample carries and stores the frame minus its noise (docs/recording.md, docs/render.md).
//
// Generator: counter-based. Byte i of a frame's noise is levels[g], g the 12-bit group
// i % 5 (lowest first) of mix(key + (i / 5 + 1) * 0x9e3779b97f4a7c15), mix the splitmix64
// finaliser. levels (noise_levels) is sigma times the standard normal quantile of
// (g + 0.5) / 4096, rounded to an integer level: Gaussian noise of `sigma` levels, integer
// valued, |z| < 3.6 (int16). Only integer arithmetic after the table, so any reader that holds
// the table regenerates the same bytes.
// Keys: frame_key(camera seed, frame number), never 0 (0 means "no regenerable noise").
// Cost: one 64-bit mix per 5 bytes: about 30 us for a 176 x 144 YUYV frame on one core.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace qs::camera_noise {

using Levels = std::array<int16_t, 4096>;

// The key of frame `frame` (1, 2, ...) of the camera seeded `camera_seed`; never 0.
uint64_t frame_key(uint64_t camera_seed, uint32_t frame);

// The 4096 integer levels of noise of `sigma` (clamped to 0..60) levels.
Levels noise_levels(float sigma);

// out[i] = levels[group of byte i of the noise keyed `key`], i in [0, n).
void fill(uint64_t key, const Levels& levels, int16_t* out, size_t n);

// Adds (sign +1) or subtracts (-1) the noise modulo 256 in place: bytes[i] += sign *
// noise[i]. Subtracting what was added restores the bytes exactly.
void apply_mod256(uint64_t key, const Levels& levels, int sign, uint8_t* bytes, size_t n);

}  // namespace qs::camera_noise
