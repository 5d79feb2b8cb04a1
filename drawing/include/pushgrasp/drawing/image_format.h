// The picture formats every drawing can be written in, chosen by the file's extension.
#pragma once

#include <optional>
#include <string>

namespace pushgrasp {

enum class ImageFormat {
  kPng,  // ".png": a raster image, 1.5 pixels per point
  kSvg,  // ".svg": vector
  kPdf,  // ".pdf": vector, one page (several for an animation)
};

// The format named by the path's extension (case-insensitive), if it is one of ours.
std::optional<ImageFormat> ImageFormatOf(const std::string& path);

// The format of `path`; throws InputError "<what> <path>: must end in .png, .svg or .pdf" if none.
ImageFormat RequireImageFormat(const std::string& what, const std::string& path);

}  // namespace pushgrasp
