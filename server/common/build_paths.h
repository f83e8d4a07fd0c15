// Where this checkout keeps its data (the NAO model, the viewer's files), fixed when CMake
// configures the build. Only one generated translation unit (build_paths.cc.in) holds the
// absolute paths, so no library or test compiles them in and object files do not depend on where
// the checkout lives. Every command takes a flag to override them (--model-dir, --web-root).
#pragma once

namespace safefall {

const char* DefaultModelDir();  // <source>/models/nao: scene.xml + nao.xml
const char* DefaultWebDir();    // <source>/web: the viewer

}  // namespace safefall
