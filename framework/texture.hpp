// Textures: 2D images with mipmaps, and cube maps in GL face order.
//
//   bumplab::Texture bricks = bumplab::Texture::from_image(normal_map);    // trilinear, repeat
//   bumplab::Texture cube = bumplab::Texture::cube_map(faces);             // linear, clamp
//   bricks.bind(0);  shader.set("u_normal_map", 0);
//
// Image row r is uploaded as texel row t = r (no flip; see image.hpp). Cube map faces are
// given in GL order +X, -X, +Y, -Y, +Z, -Z (GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), each face's
// rows indexed by t and columns by s, as the GL spec's face table defines them.
// Wraps glTexImage2D, glGenerateMipmap, glTexParameteri, glActiveTexture and glBindTexture.
#pragma once
#include <array>

#include "framework/gl.hpp"
#include "framework/image.hpp"

namespace bumplab {

class Texture {
public:
    enum class Filter { nearest, linear, trilinear };
    enum class Wrap { repeat, clamp_to_edge };

    // A 2D texture; `trilinear` builds the mipmap chain: for power-of-two sizes on the CPU,
    // level by level with glTexImage2D, the bytes llvmpipe's glGenerateMipmap makes (which costs
    // a shader compile, ~95 ms, the first time in a process); otherwise glGenerateMipmap.
    static Texture from_image(const Image& img, Filter filter = Filter::trilinear,
                              Wrap wrap = Wrap::repeat);
    // Six square faces of equal size in GL face order.
    static Texture cube_map(const std::array<Image, 6>& faces, Filter filter = Filter::linear);

    Texture(Texture&& o) noexcept;
    Texture& operator=(Texture&& o) noexcept;
    Texture(const Texture&) = delete;
    Texture& operator=(const Texture&) = delete;
    ~Texture();

    void bind(int unit) const;
    GLuint id() const { return id_; }
    GLenum target() const { return target_; }

private:
    Texture(GLuint id, GLenum target) : id_(id), target_(target) {}
    GLuint id_ = 0;
    GLenum target_ = GL_TEXTURE_2D;
};

}  // namespace bumplab
