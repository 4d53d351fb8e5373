// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Block compression, BC1, BC3, BC4 and BC5 (Direct3D's names; DXT1, DXT5, ATI1
// and ATI2 in DDS's legacy FourCCs): a 4x4 block of texels, row by row, as
// 8-bit codes, into 8 bytes (BC1, BC4) or 16 (BC3, BC5), and back. Layouts and
// palettes are Direct3D 11's (its "Texture Block Compression" page).
//
// Decoding to codes: 565 endpoints widen by bit replication; the palette's
// interpolated entries are (2a + b + 1) / 3 and (a + b + 1) / 2 for BC1's
// colours, (w0 a + w1 b + 1) / 7 and (w0 a + w1 b + 1) / 5 for BC4's, in
// integers: as bcdec rounds them, which OpenImageIO's DDS reader and
// imagecodecs share. Decoders that work in float may differ by one code.
//
// Encoders minimise the sum of squared code differences over the block
// (RGB alike for BC1): BC4 searches endpoint pairs around the block's range,
// in both of its palette modes; BC1 fits endpoints along the colours'
// principal axis, refines them by least squares and by single steps of the
// 565 grid, and takes one-colour blocks from exact tables. `effort` (0 to 100)
// widens the searches. The same block and effort give the same bytes.
// BC1 blocks are opaque: its three-colour mode is used, but never its
// transparent black.

#include "mip/block/block_format.h"

#include <array>
#include <cstdint>

namespace mip {



// 16 values -> 8 bytes, and back.
void encode_bc4(const uint8_t values[16], uint8_t block[8], int effort = bc_default_effort);
void decode_bc4(const uint8_t block[8], uint8_t values[16]);

// 16 texels of 2 channels (interleaved) -> 16 bytes: BC4 of each channel.
void encode_bc5(const uint8_t texels[32], uint8_t block[16], int effort = bc_default_effort);
void decode_bc5(const uint8_t block[16], uint8_t texels[32]);

// 16 RGBA texels (alpha ignored) -> 8 bytes; decodes alpha 255 (0 for the
// transparent entry of a three-colour block mipkit never writes).
void encode_bc1(const uint8_t rgba[64], uint8_t block[8], int effort = bc_default_effort);
void decode_bc1(const uint8_t block[8], uint8_t rgba[64]);

// 16 RGBA texels -> 16 bytes: alpha as BC4, colour as BC1 in four-colour mode
// (BC3's colour block always decodes in that mode).
void encode_bc3(const uint8_t rgba[64], uint8_t block[16], int effort = bc_default_effort);
void decode_bc3(const uint8_t block[16], uint8_t rgba[64]);

// 16 RGBA texels -> 16 bytes of BC7 (any of its eight modes), and back.
// Decoding is exact integer arithmetic, the same in every conforming decoder;
// the reserved mode decodes to transparent black. An opaque block decodes
// opaque.
void encode_bc7(const uint8_t rgba[64], uint8_t block[16], int effort = bc_default_effort);
void decode_bc7(const uint8_t block[16], uint8_t rgba[64]);

// 16 RGB texels of half floats' bits -> 16 bytes of BC6H_UF16 (unsigned: a
// negative value or NaN goes in as 0, infinity as 65504), and back to half
// bits. Decoding is exact integer arithmetic, as every conforming decoder
// does it; a reserved mode decodes to zero. The encoder minimises the
// squared difference of half bits (near a relative error in linear light).
void encode_bc6h(const uint16_t rgb[48], uint8_t block[16], int effort = bc_default_effort);
void decode_bc6h(const uint8_t block[16], uint16_t rgb[48]);

}  // namespace mip
