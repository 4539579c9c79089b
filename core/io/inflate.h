#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace stereovo {

// Decompresses the zlib stream (RFC 1950: header, RFC 1951 deflate blocks, Adler-32) in
// [in, in + in_size) into exactly out_size bytes at `out`. Returns "" on success, else a short
// description of the first defect found: a bad zlib header, a preset dictionary, an invalid
// block type or stored-block length, over-subscribed or incomplete Huffman codes (a single code
// of one bit, which RFC 1951 allows for the literal/length and distance codes, is accepted), an
// invalid code, a distance reaching before the start of the output, more or fewer bytes than
// out_size, a stream cut short, or an Adler-32 mismatch. Bytes after the Adler-32 are ignored.
// Whatever the input, nothing outside the two buffers is read or written.
std::string ZlibInflate(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size);

}  // namespace stereovo
