/* The benchmark's peer: Mesa's llvmpipe, through OSMesa, renders the standard workload
 * (README.md, "kaiten bench") so kaiten can be timed against it on the same machine in the
 * same run. The mesh is the OBJ `kaiten bench --write-obj` writes: v, vn and f a//a lines.
 *
 *   llvmpipe_peer MESH.obj WIDTH HEIGHT FRAMES SAMPLES [PNG_FOLDER]
 *   -> one line: "llvmpipe ... ms_per_frame=N" (clear, draw, resolve, read back; one warm-up
 *      frame first, for the shader compiler). LP_NUM_THREADS sets llvmpipe's threads.
 *   With PNG_FOLDER, each frame is also written there as a PNG by libpng at level 6, one
 *   after another (the end-to-end pipeline kaiten render is measured against), and the time
 *   per frame includes it. */
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct { double w, x, y, z; } Quat;

static double seconds_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static Quat about(double x, double y, double z, double degrees) {
  const double n = sqrt(x * x + y * y + z * z), h = degrees * M_PI / 360.0, s = sin(h) / n;
  Quat q = {cos(h), x * s, y * s, z * s};
  return q;
}

/* Slerp on the shorter arc, in double; the angle from atan2, stable at both ends. */
static Quat slerp(Quat a, Quat b, double t) {
  double d = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  if (d < 0) b.w = -b.w, b.x = -b.x, b.y = -b.y, b.z = -b.z, d = -d;
  const double dw = a.w - b.w, dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  const double sw = a.w + b.w, sx = a.x + b.x, sy = a.y + b.y, sz = a.z + b.z;
  const double theta = 2 * atan2(sqrt(dw * dw + dx * dx + dy * dy + dz * dz), sqrt(sw * sw + sx * sx + sy * sy + sz * sz));
  double c1 = 1 - t, c2 = t;
  if (theta > 1e-9) c1 = sin((1 - t) * theta) / sin(theta), c2 = sin(t * theta) / sin(theta);
  Quat r = {c1 * a.w + c2 * b.w, c1 * a.x + c2 * b.x, c1 * a.y + c2 * b.y, c1 * a.z + c2 * b.z};
  return r;
}

/* The rotation matrix of a unit quaternion, column-major (OpenGL's layout). */
static void rotation_matrix(Quat q, float m[16]) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  const double r[16] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y), 0,
                        2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x), 0,
                        2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y), 0,
                        0, 0, 0, 1};
  for (int i = 0; i < 16; ++i) m[i] = (float)r[i];
}

static const char *kVertex =
    "#version 330 core\n"
    "layout(location = 0) in vec3 position; layout(location = 1) in vec3 normal;\n"
    "uniform mat4 world_from_model, clip_from_world; out vec3 world_normal, world_position;\n"
    "void main() {\n"
    "  vec4 p = world_from_model * vec4(position, 1); world_position = p.xyz;\n"
    "  world_normal = mat3(world_from_model) * normal; gl_Position = clip_from_world * p;\n"
    "}\n";
/* colour = base (0.15 + 0.85 N.L) + 0.4 (N.H)^32, written without a transfer curve. */
static const char *kFragment =
    "#version 330 core\n"
    "in vec3 world_normal, world_position; out vec4 color; uniform vec3 eye;\n"
    "void main() {\n"
    "  vec3 n = normalize(world_normal), l = normalize(vec3(0.4, 0.8, 0.6)), v = normalize(eye - world_position);\n"
    "  vec3 h = normalize(l + v);\n"
    "  vec3 c = vec3(0.9, 0.55, 0.2) * (0.15 + 0.85 * max(dot(n, l), 0.0)) + vec3(0.4) * pow(max(dot(n, h), 0.0), 32.0);\n"
    "  color = vec4(c, 1);\n"
    "}\n";

static GLuint compile(GLenum kind, const char *source) {
  const GLuint s = glCreateShader(kind);
  GLint ok = 0;
  glShaderSource(s, 1, &source, NULL);
  glCompileShader(s);
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, NULL, log);
    fprintf(stderr, "llvmpipe_peer: shader: %s\n", log);
    exit(1);
  }
  return s;
}

/* One frame as an RGB PNG, libpng's default filters at zlib level 6; rows flipped (OpenGL
 * reads bottom-up). Returns 0 on success. */
static int write_png(const char *path, const unsigned char *rgba, int width, int height, unsigned char *row) {
  FILE *f = fopen(path, "wb");
  if (!f) return 1;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
  png_infop info = png ? png_create_info_struct(png) : NULL;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    fclose(f);
    return 1;
  }
  png_init_io(png, f);
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = height - 1; y >= 0; --y) {
    const unsigned char *src = rgba + (size_t)y * width * 4;
    for (int x = 0; x < width; ++x) row[3 * x] = src[4 * x], row[3 * x + 1] = src[4 * x + 1], row[3 * x + 2] = src[4 * x + 2];
    png_write_row(png, row);
  }
  png_write_end(png, NULL);
  png_destroy_write_struct(&png, &info);
  return fclose(f);
}

/* A growing array of floats or indices. */
typedef struct { void *data; size_t count, capacity, size; } Array;
static void *push(Array *a) {
  if (a->count == a->capacity) {
    a->capacity = a->capacity ? a->capacity * 2 : 4096;
    a->data = realloc(a->data, a->capacity * a->size);
    if (!a->data) { fprintf(stderr, "llvmpipe_peer: out of memory\n"); exit(1); }
  }
  return (char *)a->data + a->size * a->count++;
}

int main(int argc, char **argv) {
  if (argc != 6 && argc != 7) {
    fprintf(stderr, "usage: %s MESH.obj WIDTH HEIGHT FRAMES SAMPLES [PNG_FOLDER]\n", argv[0]);
    return 2;
  }
  const int width = atoi(argv[2]), height = atoi(argv[3]), frames = atoi(argv[4]), samples = atoi(argv[5]);
  if (width < 1 || height < 1 || frames < 1 || (samples != 1 && samples != 4 && samples != 8)) {
    fprintf(stderr, "llvmpipe_peer: bad size, frame count or sample count\n");
    return 2;
  }
  FILE *file = fopen(argv[1], "r");
  if (!file) { perror(argv[1]); return 1; }
  Array positions = {0, 0, 0, 3 * sizeof(float)}, normals = {0, 0, 0, 3 * sizeof(float)}, triangles = {0, 0, 0, 3 * sizeof(unsigned)};
  char line[512];
  while (fgets(line, sizeof line, file)) {
    if (strncmp(line, "v ", 2) == 0) {
      float *p = push(&positions);
      if (sscanf(line + 2, "%f %f %f", &p[0], &p[1], &p[2]) != 3) { fprintf(stderr, "llvmpipe_peer: bad line: %s", line); return 1; }
    } else if (strncmp(line, "vn ", 3) == 0) {
      float *n = push(&normals);
      if (sscanf(line + 3, "%f %f %f", &n[0], &n[1], &n[2]) != 3) { fprintf(stderr, "llvmpipe_peer: bad line: %s", line); return 1; }
    } else if (strncmp(line, "f ", 2) == 0) {
      unsigned *t = push(&triangles), n0, n1, n2;
      if (sscanf(line + 2, "%u//%u %u//%u %u//%u", &t[0], &n0, &t[1], &n1, &t[2], &n2) != 6) {
        fprintf(stderr, "llvmpipe_peer: faces must be a//a b//b c//c: %s", line);
        return 1;
      }
      t[0] -= 1, t[1] -= 1, t[2] -= 1;
    }
  }
  fclose(file);
  if (normals.count != positions.count || triangles.count == 0) { fprintf(stderr, "llvmpipe_peer: %s is not the benchmark's mesh\n", argv[1]); return 1; }

  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, NULL);
  unsigned char *window = malloc((size_t)width * height * 4), *pixels = malloc((size_t)width * height * 4);
  unsigned char *row = malloc((size_t)width * 3);
  const char *png_folder = argc == 7 ? argv[6] : NULL;
  if (!context || !window || !pixels || !OSMesaMakeCurrent(context, window, GL_UNSIGNED_BYTE, width, height)) {
    fprintf(stderr, "llvmpipe_peer: no OSMesa context (is libosmesa6 installed?)\n");
    return 1;
  }
  /* A multisampled framebuffer, resolved into a single-sampled one before reading back. */
  GLuint draw_fb, color, depth, resolve_fb = 0, resolved;
  glGenFramebuffers(1, &draw_fb);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fb);
  glGenRenderbuffers(1, &color);
  glBindRenderbuffer(GL_RENDERBUFFER, color);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  // A sample count the driver does not have (llvmpipe in Mesa 22 stops at 4) leaves the
  // framebuffer incomplete, and every frame would be an empty one timed: refuse instead.
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (samples > max_samples && samples > 1) {
    fprintf(stderr, "llvmpipe_peer: %d samples: this driver draws at most %d\n", samples, max_samples);
    return 1;
  }
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    fprintf(stderr, "llvmpipe_peer: the %dx%d framebuffer with %d samples is incomplete\n", width, height, samples);
    return 1;
  }
  if (samples > 1) {
    glGenFramebuffers(1, &resolve_fb);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fb);
    glGenRenderbuffers(1, &resolved);
    glBindRenderbuffer(GL_RENDERBUFFER, resolved);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolved);
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, compile(GL_VERTEX_SHADER, kVertex));
  glAttachShader(program, compile(GL_FRAGMENT_SHADER, kFragment));
  glLinkProgram(program);
  glUseProgram(program);
  GLuint vao, buffers[3];
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(3, buffers);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
  glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(positions.count * positions.size), positions.data, GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, 0);
  glEnableVertexAttribArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[1]);
  glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(normals.count * normals.size), normals.data, GL_STATIC_DRAW);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, 0);
  glEnableVertexAttribArray(1);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[2]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(triangles.count * triangles.size), triangles.data, GL_STATIC_DRAW);

  /* clip_from_world: a 45° perspective times a view from (0, 0, 4) towards the origin. */
  const float aspect = (float)width / (float)height, f = (float)(1.0 / tan(22.5 * M_PI / 180.0)), near = 0.1f, far = 100.0f;
  const float a = (far + near) / (near - far), b = 2 * far * near / (near - far);
  const float clip_from_world[16] = {f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, a, -1, 0, 0, b - 4 * a, 4};
  glUniformMatrix4fv(glGetUniformLocation(program, "clip_from_world"), 1, GL_FALSE, clip_from_world);
  glUniform3f(glGetUniformLocation(program, "eye"), 0, 0, 4);
  const GLint world_from_model = glGetUniformLocation(program, "world_from_model");
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  glViewport(0, 0, width, height);

  const Quat q0 = about(1, 0, 0, 20), q1 = about(0.3, 1, 0.2, 160);
  double start = 0;
  for (int i = -1; i < frames; ++i) { /* frame -1 warms up the shader compiler */
    if (i == 0) start = seconds_now();
    float model[16];
    rotation_matrix(slerp(q0, q1, frames > 1 && i > 0 ? (double)i / (frames - 1) : 0), model);
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fb);
    glClearColor(0.1f, 0.1f, 0.12f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glUniformMatrix4fv(world_from_model, 1, GL_FALSE, model);
    glDrawElements(GL_TRIANGLES, (GLsizei)(triangles.count * 3), GL_UNSIGNED_INT, 0);
    if (samples > 1) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fb);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fb);
      glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fb);
    }
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    if (png_folder && i >= 0) {
      char path[4096];
      snprintf(path, sizeof path, "%s/frame_%04d.png", png_folder, i);
      if (write_png(path, pixels, width, height, row) != 0) { fprintf(stderr, "llvmpipe_peer: cannot write %s\n", path); return 1; }
    }
  }
  const double elapsed = seconds_now() - start;
  printf("llvmpipe %s %dx%d samples=%d frames=%d triangles=%zu%s ms_per_frame=%.3f\n", argv[1], width, height, samples, frames,
         triangles.count, png_folder ? " with_png_level6=1" : "", elapsed * 1000 / frames);
  OSMesaDestroyContext(context);
  return 0;
}
