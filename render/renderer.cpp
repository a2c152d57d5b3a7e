#include "render/renderer.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace cslens::render {

namespace {

// Unit meshes as flat triangle lists with per-vertex normals: (3 floats position, 3 normal).
struct Mesh {
  std::vector<float> pos, nrm;
  void add(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    pos.insert(pos.end(), {p.x(), p.y(), p.z()});
    nrm.insert(nrm.end(), {n.x(), n.y(), n.z()});
  }
  GLsizei count() const { return GLsizei(pos.size() / 3); }
};

Mesh unit_box() {  // [-1, 1]^3
  Mesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = float(sign);
      Eigen::Vector3f a = Eigen::Vector3f::Zero(), b = Eigen::Vector3f::Zero();
      a[(axis + 1) % 3] = 1;
      b[(axis + 2) % 3] = 1;
      if (sign < 0) std::swap(a, b);  // counter-clockwise seen from outside
      Eigen::Vector3f c[4] = {n - a - b, n + a - b, n + a + b, n - a + b};
      for (int i : {0, 1, 2, 0, 2, 3}) m.add(c[i], n);
    }
  return m;
}

Mesh unit_cylinder(int seg = 20) {  // radius 1, z in [-1, 1]
  Mesh m;
  for (int i = 0; i < seg; ++i) {
    float a0 = float(2 * M_PI * i / seg), a1 = float(2 * M_PI * (i + 1) / seg);
    Eigen::Vector3f r0(std::cos(a0), std::sin(a0), 0), r1(std::cos(a1), std::sin(a1), 0);
    Eigen::Vector3f z(0, 0, 1);
    m.add(r0 - z, r0); m.add(r1 - z, r1); m.add(r1 + z, r1);
    m.add(r0 - z, r0); m.add(r1 + z, r1); m.add(r0 + z, r0);
    m.add(z, z); m.add(r0 + z, z); m.add(r1 + z, z);
    m.add(-z, -z); m.add(r1 - z, -z); m.add(r0 - z, -z);
  }
  return m;
}

Mesh unit_sphere(int stacks = 12, int slices = 20) {
  Mesh m;
  auto pt = [&](int i, int j) {
    float th = float(M_PI * i / stacks), ph = float(2 * M_PI * j / slices);
    return Eigen::Vector3f(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      Eigen::Vector3f a = pt(i, j), b = pt(i + 1, j), c = pt(i + 1, j + 1), d = pt(i, j + 1);
      m.add(a, a); m.add(b, b); m.add(c, c);
      m.add(a, a); m.add(c, c); m.add(d, d);
    }
  return m;
}

}  // namespace

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> buffer;  // RGBA, bottom row first (OSMesa's default)
  Mesh box = unit_box(), cylinder = unit_cylinder(), sphere = unit_sphere();
};

Renderer::Renderer(int width, int height, int supersample)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height), ss_(supersample) {
  if (width <= 0 || height <= 0 || supersample < 1)
    throw std::invalid_argument("Renderer: width, height and supersample must be positive");
  // llvmpipe's own rasteriser threads cost more than they give on frames this small; cslens
  // parallelises over tasks instead. A user's LP_NUM_THREADS is respected.
  setenv("LP_NUM_THREADS", "0", 0);
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!impl_->ctx) throw std::runtime_error("OSMesa: cannot create an off-screen GL context");
  impl_->buffer.resize(size_t(width) * ss_ * height * ss_ * 4);
}

Renderer::~Renderer() {
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

static void draw_mesh(const Mesh& m) {
  glVertexPointer(3, GL_FLOAT, 0, m.pos.data());
  glNormalPointer(GL_FLOAT, 0, m.nrm.data());
  glDrawArrays(GL_TRIANGLES, 0, m.count());
}

void Renderer::render(const Scene& scene, const Camera& camera, uint8_t* rgb_out) {
  const int W = width_ * ss_, H = height_ * ss_;
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, W, H))
    throw std::runtime_error("OSMesa: cannot make the context current");
  glViewport(0, 0, W, H);
  glClearColor(background.x(), background.y(), background.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);

  glMatrixMode(GL_PROJECTION);
  Eigen::Matrix4d P = camera.projection(double(width_) / height_);
  glLoadMatrixd(P.data());  // Eigen is column-major, as OpenGL expects
  glMatrixMode(GL_MODELVIEW);
  Eigen::Matrix4d V = camera.view();
  glLoadMatrixd(V.data());

  // One directional light from above and slightly behind the camera, plus ambient.
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  const GLfloat light_dir[4] = {-0.3f, 0.2f, 1.0f, 0.0f};  // world frame (w = 0: directional)
  const GLfloat diffuse[4] = {0.65f, 0.65f, 0.65f, 1.0f};
  const GLfloat ambient[4] = {0.4f, 0.4f, 0.4f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);

  auto draw = [&](const Primitive& p) {
    glPushMatrix();
    Eigen::Matrix4d M = p.pose.matrix();
    glMultMatrixd(M.data());
    const Mesh* mesh = &impl_->box;
    if (p.shape == Shape::Box) {
      glScaled(p.size.x(), p.size.y(), p.size.z());
    } else if (p.shape == Shape::Cylinder) {
      glScaled(p.size.x(), p.size.x(), p.size.z());
      mesh = &impl_->cylinder;
    } else {
      glScaled(p.size.x(), p.size.x(), p.size.x());
      mesh = &impl_->sphere;
    }
    glColor4f(p.rgb.x(), p.rgb.y(), p.rgb.z(), p.alpha);
    draw_mesh(*mesh);
    glPopMatrix();
  };
  for (const auto& p : scene)
    if (p.alpha >= 1.0f) draw(p);
  bool any_blend = false;
  for (const auto& p : scene) any_blend |= p.alpha < 1.0f;
  if (any_blend) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const auto& p : scene)
      if (p.alpha < 1.0f) draw(p);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glFinish();  // the buffer is complete only after glFinish

  // Flip rows (OSMesa's are bottom-up), drop alpha, average ss x ss blocks.
  const uint8_t* src = impl_->buffer.data();
  const int k = ss_;
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c)
      for (int ch = 0; ch < 3; ++ch) {
        int sum = 0;
        for (int dy = 0; dy < k; ++dy)
          for (int dx = 0; dx < k; ++dx) {
            int sr = H - 1 - (r * k + dy), sc = c * k + dx;
            sum += src[(size_t(sr) * W + sc) * 4 + ch];
          }
        rgb_out[(size_t(r) * width_ + c) * 3 + ch] = uint8_t((sum + k * k / 2) / (k * k));
      }
}

Image Renderer::render(const Scene& scene, const Camera& camera) {
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgb.resize(size_t(width_) * height_ * 3);
  render(scene, camera, img.rgb.data());
  return img;
}

}  // namespace cslens::render
