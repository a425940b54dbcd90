// Image: 8-bit pixels in memory, and PNG files.
//
//   bumplab::Image img(64, 32, 3);          // black RGB
//   img.at(x, y)[0] = 255;                  // red at column x, row y
//   bumplab::write_png("out.png", img);     // atomic: temp file, then rename
//   bumplab::Image back = bumplab::read_png("out.png");
//
// Row 0 is the first row in memory. In a PNG it is the top row; uploaded as a texture it is
// the row at t = 0 (GL's convention, no flip). Framebuffer read-back (bottom-up in GL) is
// turned top-down in exactly one place: image_from_bottom_up().
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace bumplab {

struct Image {
    int width = 0;
    int height = 0;
    int channels = 0;  // 1 (grey), 3 (RGB) or 4 (RGBA)
    std::vector<std::uint8_t> pixels;  // row-major, rows of width * channels bytes

    Image() = default;
    Image(int w, int h, int c);

    std::uint8_t* at(int x, int y) { return &pixels[index(x, y)]; }
    const std::uint8_t* at(int x, int y) const { return &pixels[index(x, y)]; }
    bool empty() const { return pixels.empty(); }

private:
    std::size_t index(int x, int y) const {
        return (static_cast<std::size_t>(y) * width + x) * channels;
    }
};

// Reads a PNG (any bit depth stb accepts, converted to 8 bits), keeping its channel count
// unless `want_channels` (1, 3 or 4) is given. A missing, unreadable or malformed file, one
// that is not a regular file, or one over the limits below is an InputError naming the file.
Image read_png(const std::string& path, int want_channels = 0);
// The same checks and decoding for a PNG already in memory; `name` names it in messages.
Image decode_png(const std::uint8_t* bytes, std::size_t size, const std::string& name, int want_channels = 0);
// What read_png accepts: the file's size, and the size its header declares (checked before
// decoding, which allocates that much).
constexpr long long kMaxPngFileBytes = 256ll << 20;
constexpr int kMaxPngSide = 16384;
constexpr long long kMaxPngPixels = 32ll << 20;

// Writes `img` as PNG through a temporary file in the same folder and a rename, so a reader
// never sees half a file. The bytes depend only on the pixels. Throws Error on failure.
// PngSpeed::fast: for files a program reads once (a probe's renders, the grader's report
// images): zlib at its fastest level, about six times quicker to write than the default and
// about 1.5 times larger; the same pixels. The default (stb's encoder) is for files people
// keep (demos, docs/images, the shipped reference data).
enum class PngSpeed { small, fast };
void write_png(const std::string& path, const Image& img, PngSpeed speed = PngSpeed::small);

// The PNG bytes write_png would write.
std::vector<std::uint8_t> encode_png(const Image& img, PngSpeed speed = PngSpeed::small);

// Builds a top-down Image from rows stored bottom-up (glReadPixels order).
Image image_from_bottom_up(int w, int h, int channels, const std::uint8_t* data);

// Per-channel comparison of two images of the same shape.
struct ImageDiff {
    int max_abs = 0;               // largest |a - b| over all channels, 0..255
    double mean_abs = 0.0;         // mean |a - b| over all channels
    std::size_t pixels_over = 0;   // pixels where some channel differs by more than `tolerance`
    double fraction_over = 0.0;    // pixels_over / (width * height)
};
ImageDiff compare_images(const Image& a, const Image& b, int tolerance = 0);

// A cube map's six RGB faces stacked top to bottom in GL face order (size x 6 size), as one
// PNG holds them; and back. Throw Error for faces of different sizes or a wrong shape.
Image stack_cube_faces(const std::array<Image, 6>& faces);
std::array<Image, 6> unstack_cube_faces(const Image& stacked);

// Writes bytes to `path` atomically (temp file in the same folder, then rename). A failed
// write (a full disk, a file size limit, an I/O error) is an Error naming `path` and the
// cause, and leaves neither the temporary file nor a partial `path` behind.
void write_file_atomic(const std::string& path, const void* data, std::size_t size);

}  // namespace bumplab
