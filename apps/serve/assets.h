// The files compiled into the binary (apps/serve/embed_assets.cmake): the page's (web/) and the
// bundled configs (configs/*.yaml, configs/parts/*.yaml), so that `pushgrasp serve` reads no file of
// its own at run time.
#pragma once

#include <span>
#include <string_view>

namespace pushgrasp::serve {

struct Asset {
  std::string_view name;     // "app.js", "default.yaml", "parts/gear.yaml"
  std::string_view content;
};

std::span<const Asset> WebAssets();       // web/'s files
std::span<const Asset> BundledConfigs();  // the scenarios and the part files they name

}  // namespace pushgrasp::serve
