#pragma once
/// @file GlFunctions.h
/// @brief The OpenGL 3.3 core entry points isolab-view uses, loaded at run time through
/// glfwGetProcAddress once a context is current (no loader library, no libGL link). Each is a
/// pointer in isolab::view::gl named without the "gl" prefix: gl::DrawElements(...).
#include <string>
#include <GL/glcorearb.h>

// X(PFN-name part, function name without "gl")
#define ISOLAB_VIEW_GL_FUNCTIONS(X)                                                                       \
    X(ACTIVETEXTURE, ActiveTexture) X(ATTACHSHADER, AttachShader) X(BINDBUFFER, BindBuffer)               \
    X(BINDFRAMEBUFFER, BindFramebuffer) X(BINDRENDERBUFFER, BindRenderbuffer) X(BINDTEXTURE, BindTexture) \
    X(BINDVERTEXARRAY, BindVertexArray) X(BLENDFUNC, BlendFunc) X(BUFFERDATA, BufferData)                 \
    X(CHECKFRAMEBUFFERSTATUS, CheckFramebufferStatus) X(CLEAR, Clear) X(CLEARCOLOR, ClearColor)           \
    X(COMPILESHADER, CompileShader) X(CREATEPROGRAM, CreateProgram) X(CREATESHADER, CreateShader)         \
    X(DELETEBUFFERS, DeleteBuffers) X(DELETEFRAMEBUFFERS, DeleteFramebuffers)                             \
    X(DELETEPROGRAM, DeleteProgram) X(DELETERENDERBUFFERS, DeleteRenderbuffers)                           \
    X(DELETESHADER, DeleteShader) X(DELETETEXTURES, DeleteTextures)                                       \
    X(DELETEVERTEXARRAYS, DeleteVertexArrays) X(DEPTHFUNC, DepthFunc) X(DEPTHMASK, DepthMask)             \
    X(DISABLE, Disable) X(DRAWARRAYS, DrawArrays) X(DRAWELEMENTS, DrawElements) X(ENABLE, Enable)         \
    X(ENABLEVERTEXATTRIBARRAY, EnableVertexAttribArray) X(FINISH, Finish)                                 \
    X(FRAMEBUFFERRENDERBUFFER, FramebufferRenderbuffer) X(GENBUFFERS, GenBuffers)                         \
    X(GENFRAMEBUFFERS, GenFramebuffers) X(GENRENDERBUFFERS, GenRenderbuffers) X(GENTEXTURES, GenTextures) \
    X(GENVERTEXARRAYS, GenVertexArrays) X(GETERROR, GetError) X(GETPROGRAMINFOLOG, GetProgramInfoLog)     \
    X(GETPROGRAMIV, GetProgramiv) X(GETSHADERINFOLOG, GetShaderInfoLog) X(GETSHADERIV, GetShaderiv)       \
    X(GETSTRING, GetString) X(GETUNIFORMLOCATION, GetUniformLocation) X(LINEWIDTH, LineWidth)             \
    X(LINKPROGRAM, LinkProgram) X(PIXELSTOREI, PixelStorei) X(POLYGONMODE, PolygonMode)                   \
    X(POLYGONOFFSET, PolygonOffset) X(READBUFFER, ReadBuffer) X(READPIXELS, ReadPixels)                   \
    X(RENDERBUFFERSTORAGE, RenderbufferStorage) X(SHADERSOURCE, ShaderSource) X(TEXIMAGE2D, TexImage2D)   \
    X(TEXPARAMETERI, TexParameteri) X(UNIFORM1I, Uniform1i) X(UNIFORM1F, Uniform1f) X(UNIFORM2F, Uniform2f)                       \
    X(UNIFORM3FV, Uniform3fv) X(UNIFORM4FV, Uniform4fv) X(UNIFORMMATRIX4FV, UniformMatrix4fv) X(USEPROGRAM, UseProgram)             \
    X(VERTEXATTRIBPOINTER, VertexAttribPointer) X(VIEWPORT, Viewport)

namespace isolab::view::gl {

#define ISOLAB_VIEW_GL_DECLARE(upper, name) inline PFNGL##upper##PROC name = nullptr;
ISOLAB_VIEW_GL_FUNCTIONS(ISOLAB_VIEW_GL_DECLARE)
#undef ISOLAB_VIEW_GL_DECLARE

/// Loads every entry point from the current context.
/// @return empty on success, else the name of the first function the driver does not provide.
std::string loadFunctions();

}  // namespace isolab::view::gl
