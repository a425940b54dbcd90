#include "framework/texture.hpp"

#include <algorithm>
#include <cstdint>

#include "framework/error.hpp"

namespace bumplab {

static GLenum pixel_format(const Image& img) {
    switch (img.channels) {
        case 1: return GL_RED;
        case 3: return GL_RGB;
        case 4: return GL_RGBA;
    }
    throw Error("texture: unsupported channel count " + std::to_string(img.channels));
}

static GLenum internal_format(const Image& img) {
    return img.channels == 1 ? GL_R8 : img.channels == 3 ? GL_RGB8 : GL_RGBA8;
}

static void set_filter(GLenum target, Texture::Filter filter) {
    const GLint mag = filter == Texture::Filter::nearest ? GL_NEAREST : GL_LINEAR;
    const GLint min = filter == Texture::Filter::trilinear ? GL_LINEAR_MIPMAP_LINEAR : mag;
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, min);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, mag);
}

// The next mipmap level of a power-of-two image, as llvmpipe's glGenerateMipmap makes it
// (measured: the same bytes, framework/texture_test.cpp): a bilinear sample at the centre of
// each 2x2 block, two 8-bit lerps by one half that each round up, (p + q + 1) / 2. A side
// already 1 stays 1. Made on the CPU because llvmpipe compiles a shader for the first
// glGenerateMipmap of a process: about 95 ms of a lab's 0.3 s start (docs/performance.md).
static Image half_size(const Image& src) {
    const int w = std::max(1, src.width / 2), h = std::max(1, src.height / 2);
    const int dx = src.width > 1 ? 1 : 0, dy = src.height > 1 ? 1 : 0;
    auto half = [](int p, int q) { return (p + q + 1) / 2; };
    Image dst(w, h, src.channels);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < src.channels; ++c) {
                const int x0 = x * (1 + dx), y0 = y * (1 + dy);
                const int top = half(src.at(x0, y0)[c], src.at(x0 + dx, y0)[c]);
                const int bottom = half(src.at(x0, y0 + dy)[c], src.at(x0 + dx, y0 + dy)[c]);
                dst.at(x, y)[c] = std::uint8_t(half(top, bottom));
            }
    return dst;
}

static bool power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

Texture Texture::from_image(const Image& img, Filter filter, Wrap wrap) {
    if (img.empty()) throw Error("texture: the image is empty");
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, internal_format(img), img.width, img.height, 0,
                 pixel_format(img), GL_UNSIGNED_BYTE, img.pixels.data());
    if (filter == Filter::trilinear) {
        if (power_of_two(img.width) && power_of_two(img.height)) {
            // Each level from the one before (the first from img itself), down to 1 x 1.
            const Image* from = &img;
            Image level;
            for (int l = 1; from->width > 1 || from->height > 1; ++l) {
                level = half_size(*from);
                glTexImage2D(GL_TEXTURE_2D, l, internal_format(level), level.width, level.height, 0,
                             pixel_format(level), GL_UNSIGNED_BYTE, level.pixels.data());
                from = &level;
            }
        } else {
            glGenerateMipmap(GL_TEXTURE_2D);
        }
    }
    set_filter(GL_TEXTURE_2D, filter);
    const GLint w = wrap == Wrap::repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, w);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, w);
    return Texture(id, GL_TEXTURE_2D);
}

Texture Texture::cube_map(const std::array<Image, 6>& faces, Filter filter) {
    const int size = faces[0].width;
    for (int f = 0; f < 6; ++f)
        if (faces[f].empty() || faces[f].width != size || faces[f].height != size ||
            faces[f].channels != faces[0].channels)
            throw Error("cube map: face " + std::to_string(f) +
                        " is not a square image of the same size and channels as face 0");
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_CUBE_MAP, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int f = 0; f < 6; ++f)
        glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, internal_format(faces[f]), size, size,
                     0, pixel_format(faces[f]), GL_UNSIGNED_BYTE, faces[f].pixels.data());
    if (filter == Filter::trilinear) glGenerateMipmap(GL_TEXTURE_CUBE_MAP);
    set_filter(GL_TEXTURE_CUBE_MAP, filter);
    for (GLenum p : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        glTexParameteri(GL_TEXTURE_CUBE_MAP, p, GL_CLAMP_TO_EDGE);
    return Texture(id, GL_TEXTURE_CUBE_MAP);
}

Texture::Texture(Texture&& o) noexcept : id_(o.id_), target_(o.target_) { o.id_ = 0; }

Texture& Texture::operator=(Texture&& o) noexcept {
    if (this != &o) {
        if (id_) glDeleteTextures(1, &id_);
        id_ = o.id_;
        target_ = o.target_;
        o.id_ = 0;
    }
    return *this;
}

Texture::~Texture() {
    if (id_) glDeleteTextures(1, &id_);
}

void Texture::bind(int unit) const {
    glActiveTexture(GL_TEXTURE0 + unit);
    glBindTexture(target_, id_);
}

}  // namespace bumplab
