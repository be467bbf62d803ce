// The OSMesa backend: fixed-function OpenGL into an offscreen buffer, software
// rasterised by Mesa (llvmpipe), single-threaded when LP_NUM_THREADS=0.
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim_bridge/renderer.hpp"

namespace follow::sim {
namespace {

using scenario::Colour;

void colour(const Colour& c, const Colour& tint = {1, 1, 1, 1}) {
  glColor3d(std::min(1.0, c.r * tint.r), std::min(1.0, c.g * tint.g), std::min(1.0, c.b * tint.b));
}

// A unit cube centred at the origin, with normals.
void unit_box() {
  static const float n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  static const float v[6][4][3] = {
      {{.5f, -.5f, -.5f}, {.5f, .5f, -.5f}, {.5f, .5f, .5f}, {.5f, -.5f, .5f}},
      {{-.5f, -.5f, -.5f}, {-.5f, -.5f, .5f}, {-.5f, .5f, .5f}, {-.5f, .5f, -.5f}},
      {{-.5f, .5f, -.5f}, {-.5f, .5f, .5f}, {.5f, .5f, .5f}, {.5f, .5f, -.5f}},
      {{-.5f, -.5f, -.5f}, {.5f, -.5f, -.5f}, {.5f, -.5f, .5f}, {-.5f, -.5f, .5f}},
      {{-.5f, -.5f, .5f}, {.5f, -.5f, .5f}, {.5f, .5f, .5f}, {-.5f, .5f, .5f}},
      {{-.5f, -.5f, -.5f}, {-.5f, .5f, -.5f}, {.5f, .5f, -.5f}, {.5f, -.5f, -.5f}}};
  glBegin(GL_QUADS);
  for (int f = 0; f < 6; ++f) {
    glNormal3fv(n[f]);
    for (int k = 0; k < 4; ++k) glVertex3fv(v[f][k]);
  }
  glEnd();
}

// A unit cylinder (radius 0.5, height 1) about z, centred at the origin.
void unit_cylinder(int sides) {
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= sides; ++i) {
    const double a = 2 * M_PI * i / sides;
    glNormal3d(std::cos(a), std::sin(a), 0);
    glVertex3d(0.5 * std::cos(a), 0.5 * std::sin(a), -0.5);
    glVertex3d(0.5 * std::cos(a), 0.5 * std::sin(a), 0.5);
  }
  glEnd();
  for (int cap = -1; cap <= 1; cap += 2) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, 0, cap);
    glVertex3d(0, 0, 0.5 * cap);
    for (int i = 0; i <= sides; ++i) {
      const double a = 2 * M_PI * (cap > 0 ? i : sides - i) / sides;
      glVertex3d(0.5 * std::cos(a), 0.5 * std::sin(a), 0.5 * cap);
    }
    glEnd();
  }
}

void multiply(const Eigen::Isometry3d& X) {
  const Eigen::Matrix4d m = X.matrix();
  glMultMatrixd(m.data());  // Eigen is column-major, as OpenGL wants
}

class OsmesaRenderer final : public Renderer {
 public:
  OsmesaRenderer(const scenario::World& world, const RenderOptions& options)
      : Renderer(options), buffer_(static_cast<std::size_t>(options.width) * options.height * 4) {
    if (options.width < 1 || options.height < 1 || options.width > 640 || options.height > 480)
      throw std::invalid_argument("camera image " + std::to_string(options.width) + "x" +
                                  std::to_string(options.height) + " is outside 1x1 .. 640x480");
    if (!(options.horizontal_fov > 0 && options.horizontal_fov < M_PI))
      throw std::invalid_argument("camera horizontal field of view must be in (0, pi) rad");
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (ctx_ == nullptr) throw std::runtime_error("OSMesa: cannot create a rendering context");
    make_current();
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // top row first, as sensor_msgs/Image wants
    box_ = glGenLists(2);
    glNewList(box_, GL_COMPILE);
    unit_box();
    glEndList();
    cylinder_ = box_ + 1;
    glNewList(cylinder_, GL_COMPILE);
    unit_cylinder(16);
    glEndList();
    set_world(world);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glShadeModel(GL_SMOOTH);
  }

  ~OsmesaRenderer() override {
    if (ctx_ != nullptr) OSMesaDestroyContext(ctx_);
  }

  int person_triangles() const override { return 9 * 12; }  // nine boxes
  void set_world(const scenario::World& world) override { solids_ = world.solids; }

 protected:
  void do_render(const FrameState& s, std::uint8_t* rgb) override {
    make_current();
    glViewport(0, 0, options_.width, options_.height);
    glClearColor(0.55f, 0.6f, 0.65f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    const double n = options_.near_clip, f = options_.far_clip;
    const double half_w = n * std::tan(options_.horizontal_fov / 2);
    const double half_h = half_w * options_.height / options_.width;
    glFrustum(-half_w, half_w, -half_h, half_h, n, f);

    // OpenGL's eye looks down -z with y up; the optical frame looks down +z with y down.
    glMatrixMode(GL_MODELVIEW);
    Eigen::Isometry3d X_CE = Eigen::Isometry3d::Identity();
    X_CE.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
    const Eigen::Matrix4d view = (s.X_WC * X_CE).inverse().matrix();
    glLoadMatrixd(view.data());

    const Appearance& a = s.appearance;
    const Eigen::Vector3d to_light = -a.light_direction.normalized();
    const GLfloat position[4] = {static_cast<GLfloat>(to_light.x()), static_cast<GLfloat>(to_light.y()),
                                 static_cast<GLfloat>(to_light.z()), 0.0f};
    const auto k = static_cast<GLfloat>(a.light_scale);
    const GLfloat diffuse[4] = {0.7f * k, 0.7f * k, 0.7f * k, 1}, ambient[4] = {0.45f * k, 0.45f * k, 0.45f * k, 1};
    glLightfv(GL_LIGHT0, GL_POSITION, position);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
    glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
    const GLfloat no_ambient[4] = {0, 0, 0, 1};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, no_ambient);

    for (std::size_t i = 0; i < solids_.size(); ++i)
      draw_solid(solids_[i], i < a.solid_colours.size() ? a.solid_colours[i] : solids_[i].colour, a);
    if (s.person_visible) draw_person(s.X_WH, s.walk_phase, a);
    glFinish();
    const std::size_t pixels = static_cast<std::size_t>(options_.width) * options_.height;
    for (std::size_t i = 0; i < pixels; ++i) {
      rgb[3 * i + 0] = buffer_[4 * i + 0];
      rgb[3 * i + 1] = buffer_[4 * i + 1];
      rgb[3 * i + 2] = buffer_[4 * i + 2];
    }
  }

 private:
  void make_current() {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, options_.width, options_.height))
      throw std::runtime_error("OSMesa: cannot make the rendering context current");
  }

  void draw_solid(const scenario::Solid& solid, const scenario::Colour& own, const Appearance& a) {
    glPushMatrix();
    multiply(solid.X_WS);
    if (solid.shape == scenario::SolidShape::kPlane) {
      colour(own, a.floor_tint);
      const double hx = std::min(solid.size.x(), 60.0) / 2, hy = std::min(solid.size.y(), 60.0) / 2;
      glBegin(GL_QUADS);
      glNormal3d(0, 0, 1);
      glVertex3d(-hx, -hy, 0);
      glVertex3d(hx, -hy, 0);
      glVertex3d(hx, hy, 0);
      glVertex3d(-hx, hy, 0);
      glEnd();
    } else {
      const scenario::Colour tint = solid.role == scenario::SolidRole::kWall    ? a.wall_tint
                                    : solid.role == scenario::SolidRole::kFloor ? a.floor_tint
                                                                                : scenario::Colour{1, 1, 1, 1};
      colour(own, tint);
      glScaled(solid.size.x(), solid.size.y(), solid.size.z());
      glCallList(solid.shape == scenario::SolidShape::kCylinder ? cylinder_ : box_);
    }
    glPopMatrix();
  }

  // A box of size (sx, sy, sz) hanging from a joint at `pivot` (in the person's frame),
  // swung by `angle` about the person's y axis: limbs swing fore and aft.
  void limb(const Eigen::Vector3d& pivot, double angle, double sx, double sy, double sz, bool hanging = true) {
    glPushMatrix();
    glTranslated(pivot.x(), pivot.y(), pivot.z());
    glRotated(angle * 180.0 / M_PI, 0, 1, 0);
    glTranslated(0, 0, hanging ? -sz / 2 : sz / 2);
    glScaled(sx, sy, sz);
    glCallList(box_);
    glPopMatrix();
  }

  void draw_person(const Eigen::Isometry3d& X_WH, double phase, const Appearance& a) {
    const double swing = std::sin(2 * M_PI * phase);
    const double leg = 0.45 * swing, arm = 0.35 * swing;
    glPushMatrix();
    multiply(X_WH);
    const double k = a.person_height / 1.72;  // the figure below is 1.72 m tall
    glScaled(k, k, k);
    colour(a.trousers);
    limb({0, 0.1, 0.88}, -leg, 0.14, 0.13, 0.86);  // left leg
    limb({0, -0.1, 0.88}, leg, 0.14, 0.13, 0.86);  // right leg
    limb({0, 0, 0.82}, 0, 0.22, 0.34, 0.14, false);  // hips
    colour(a.shirt);
    limb({0, 0, 0.96}, 0, 0.24, 0.40, 0.50, false);  // torso
    limb({0, 0.245, 1.43}, arm, 0.09, 0.09, 0.58);   // left arm swings against the left leg
    limb({0, -0.245, 1.43}, -arm, 0.09, 0.09, 0.58); // right arm
    colour(a.skin);
    limb({0, 0, 1.46}, 0, 0.10, 0.10, 0.05, false);  // neck
    limb({0, 0, 1.51}, 0, 0.20, 0.17, 0.21, false);  // head
    glPopMatrix();
  }

  OSMesaContext ctx_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  std::vector<scenario::Solid> solids_;
  GLuint box_ = 0, cylinder_ = 0;
};

}  // namespace

std::unique_ptr<Renderer> make_osmesa_renderer(const scenario::World& world, const RenderOptions& options) {
  return std::make_unique<OsmesaRenderer>(world, options);
}

}  // namespace follow::sim
