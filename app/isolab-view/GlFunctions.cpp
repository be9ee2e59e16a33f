#include "GlFunctions.h"

#include <GLFW/glfw3.h>

namespace isolab::view::gl {

std::string loadFunctions() {
#define ISOLAB_VIEW_GL_LOAD(upper, name)                                              \
    name = reinterpret_cast<PFNGL##upper##PROC>(glfwGetProcAddress("gl" #name));     \
    if (name == nullptr) return "gl" #name;
    ISOLAB_VIEW_GL_FUNCTIONS(ISOLAB_VIEW_GL_LOAD)
#undef ISOLAB_VIEW_GL_LOAD
    return {};
}

}  // namespace isolab::view::gl
