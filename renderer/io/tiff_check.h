// kaiten renderer: a TIFF's deflate (zip) strips inflated before OpenImageIO decodes them.
// OpenImageIO 2.4 decodes a strip whose zip data does not inflate (zeroed, cut, or junk
// from its first byte) as zeros and says nothing, neither in the read's result nor as an
// error it holds: such a file passed against a black golden. zlib says what is wrong.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace kaiten {

// "" when the file is no classic TIFF with deflate compression, or each of its first image's
// strips (or tiles) inflates to its end; else what is wrong, naming the strip:
// "strip 1 of 2 (at byte 372): its zip data does not inflate (zlib: incorrect header check)".
// Strips past the file's end are left to libtiff, which says so itself.
std::string tiff_deflate_problem(std::span<const std::uint8_t> file);

}  // namespace kaiten
