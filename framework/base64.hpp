// base64: bytes as RFC 4648 base64 text (the standard alphabet, '=' padding, no line breaks),
// the project's one encoder, for data: URIs.
//
//   const std::string uri = "data:image/png;base64," + bumplab::base64(png_bytes);
//
// The glTF writer's buffers are encoded by tinygltf itself (meshio.cpp); this one serves the
// rest (the grader's report.html inlines its images with it). Tests in base64_test.cpp.
#pragma once
#include <string>
#include <string_view>

namespace bumplab {

std::string base64(std::string_view bytes);
// The same, appended to `out` (a page that inlines megabytes of pictures makes no copy).
void base64_append(std::string& out, std::string_view bytes);

}  // namespace bumplab
