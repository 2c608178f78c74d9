/* SPDX-License-Identifier: MIT
 * render/impostor.c: spheres drawn as impostors. Each sphere is one camera-facing quad; its
 * fragment shader casts the pixel's view ray at the sphere (orthographic: along -z from the
 * pixel; perspective: from the eye through the pixel), discards the pixels that miss, and at the
 * hit point p with normal n = (p - c) / r writes
 *     colour = base (AMBIENT + DIFFUSE max(0, n.l)) + SPECULAR max(0, n.h)^SHININESS,
 *     h = normalize(l + (0, 0, 1)),
 * (render.h's constants, the light fixed in eye space) and the depth of p, so spheres intersect
 * and occlude exactly as real ones do. Per-pixel lighting of the exact surface: no tessellation,
 * no Gouraud error, four vertices per sphere whatever its size.
 * The quads are as big as the sphere in the orthographic view and 1.5 times bigger in the
 * perspective one, which covers the silhouette's growth toward the edge of a 30 degree field. */
#include <stdio.h>
#include <stdlib.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include "render_internal.h"

static const char *vertex_src =
    "#version 120\n"
    "uniform float u_grow;\n"
    "varying vec3 v_pos, v_ctr, v_col;\n"
    "varying float v_r;\n"
    "void main() {\n"
    "    vec4 c = gl_ModelViewMatrix * gl_Vertex;\n"
    "    float r = gl_MultiTexCoord0.z;\n"
    "    vec4 p = c + vec4(gl_MultiTexCoord0.xy * (r * u_grow), 0.0, 0.0);\n"
    "    v_pos = p.xyz;\n"
    "    v_ctr = c.xyz;\n"
    "    v_r = r;\n"
    "    v_col = gl_Color.rgb;\n"
    "    gl_Position = gl_ProjectionMatrix * p;\n"
    "}\n";

/* A format: the light's direction and coefficients are printed in from render.h. */
static const char *fragment_fmt =
    "#version 120\n"
    "uniform int u_persp;\n"
    "varying vec3 v_pos, v_ctr, v_col;\n"
    "varying float v_r;\n"
    "void main() {\n"
    "    vec3 p;\n"
    "    if (u_persp == 0) {\n"
    "        vec2 d = v_pos.xy - v_ctr.xy;\n"
    "        float q = v_r * v_r - dot(d, d);\n"
    "        if (q < 0.0) discard;\n"
    "        p = vec3(v_pos.xy, v_ctr.z + sqrt(q));\n"
    "    } else {\n"
    "        vec3 dir = normalize(v_pos);\n"
    "        float b = dot(dir, v_ctr);\n"
    "        float q = b * b - dot(v_ctr, v_ctr) + v_r * v_r;\n"
    "        if (q < 0.0) discard;\n"
    "        p = (b - sqrt(q)) * dir;\n"
    "    }\n"
    "    vec3 n = (p - v_ctr) / v_r;\n"
    "    vec3 l = normalize(vec3(%.6f, %.6f, %.6f));\n"
    "    vec3 h = normalize(l + vec3(0.0, 0.0, 1.0));\n"
    "    float nl = max(dot(n, l), 0.0), nh = max(dot(n, h), 0.0);\n"
    "    vec3 col = v_col * (%.6f + %.6f * nl) + %.6f * pow(nh, %.6f);\n"
    "    gl_FragColor = vec4(min(col, vec3(1.0)), 1.0);\n"
    "    vec4 clip = gl_ProjectionMatrix * vec4(p, 1.0);\n"
    "    gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;\n"
    "}\n";

static GLuint compile(GLenum kind, const char *src, struct dem_error *err)
{
    GLuint s = glCreateShader(kind);
    GLint ok = 0;
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        dem_error_set(err, RENDER_ERR_GL, "impostor: %s shader does not compile: %s",
                      kind == GL_VERTEX_SHADER ? "vertex" : "fragment", log);
        glDeleteShader(s);
        return 0;
    }
    return s;
}

enum render_status render_impostor_init(struct render_impostor *im, struct dem_error *err)
{
    im->buf = NULL;
    im->cap = 0;
    static const double l[3] = RENDER_LIGHT_DIR;
    char fragment_src[2048];
    snprintf(fragment_src, sizeof fragment_src, fragment_fmt, l[0], l[1], l[2],
             RENDER_LIGHT_AMBIENT, RENDER_LIGHT_DIFFUSE, RENDER_LIGHT_SPECULAR,
             RENDER_LIGHT_SHININESS);
    GLuint vs = compile(GL_VERTEX_SHADER, vertex_src, err);
    GLuint fs = vs ? compile(GL_FRAGMENT_SHADER, fragment_src, err) : 0;
    if (!fs) {
        if (vs)
            glDeleteShader(vs);
        return RENDER_ERR_GL;
    }
    im->prog = glCreateProgram();
    glAttachShader(im->prog, vs);
    glAttachShader(im->prog, fs);
    glLinkProgram(im->prog);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(im->prog, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[512] = "";
        glGetProgramInfoLog(im->prog, sizeof log, NULL, log);
        dem_error_set(err, RENDER_ERR_GL, "impostor: shaders do not link: %s", log);
        glDeleteProgram(im->prog);
        im->prog = 0;
        return RENDER_ERR_GL;
    }
    im->loc_persp = glGetUniformLocation(im->prog, "u_persp");
    im->loc_grow = glGetUniformLocation(im->prog, "u_grow");
    return RENDER_OK;
}

void render_impostor_release(struct render_impostor *im)
{
    free(im->buf); /* the program goes with the OSMesa context */
    im->buf = NULL;
    im->cap = 0;
}

enum render_status render_impostor_draw(struct render_impostor *im, size_t n, const float *sph,
                                        int perspective)
{
    if (!n)
        return RENDER_OK;
    if (im->cap < n) {
        float *b = realloc(im->buf, n * 4 * 9 * sizeof *b);
        if (!b)
            return RENDER_ERR_NOMEM;
        im->buf = b;
        im->cap = n;
    }
    static const float corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    float *v = im->buf;
    for (size_t i = 0; i < n; i++) {
        const float *s = sph + 7 * i; /* x, y, z, r, red, green, blue */
        for (int k = 0; k < 4; k++) {
            v[0] = s[0], v[1] = s[1], v[2] = s[2];
            v[3] = corner[k][0], v[4] = corner[k][1], v[5] = s[3];
            v[6] = s[4], v[7] = s[5], v[8] = s[6];
            v += 9;
        }
    }
    glUseProgram(im->prog);
    glUniform1i(im->loc_persp, perspective);
    glUniform1f(im->loc_grow, perspective ? 1.5f : 1.0f);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 9 * sizeof(float), im->buf);
    glTexCoordPointer(3, GL_FLOAT, 9 * sizeof(float), im->buf + 3);
    glColorPointer(3, GL_FLOAT, 9 * sizeof(float), im->buf + 6);
    glDrawArrays(GL_QUADS, 0, (GLsizei)(4 * n));
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    glUseProgram(0);
    return RENDER_OK;
}
