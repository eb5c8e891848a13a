// version.h - the product version, shared by the CLI and the wasm module.
#pragma once
namespace wt {
constexpr const char* kVersion = "0.1.0";
}
