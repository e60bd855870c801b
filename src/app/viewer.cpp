#include "app/viewer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <tuple>

#include "app/controls.h"
#include "app/explain.h"
#include "app/frame.h"
#include "app/key_bindings.h"
#include "terminal/cell_encoder.h"
#include "terminal/rgb8.h"

namespace rt {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kOrbitStep = 5.0 * kDegree;    // arrows, h j k l
constexpr double kRotateStep = 15.0 * kDegree;  // x y z, 1 2 3
constexpr double kDollyStep = 0.9;              // w: 10% closer
constexpr double kPanStep = 0.05;               // a d PgUp PgDn: 5% of the distance
constexpr double kZoomStep = 1.1;               // + -: 10% magnification
constexpr double kDragDegreesPerCell = 2.0;     // a drag without selection orbits
const Color kHighlight{1.0, 0.75, 0.1};         // selection tint and outline (linear)
constexpr int kExplainWheelLines = 3;           // the wheel scrolls the `i` overlay
constexpr int kExplainColumnStep = 8;           // Left, Right scroll it sideways
constexpr int kExplainAll = 1 << 20;            // Home, End: as far as the text goes

// The `i` overlay's scrolling keys: by lines, by pages (the picture less one line), by columns.
struct ScrollKey {
  Key key;
  int lines, pages, columns;
};
constexpr ScrollKey kScrollKeys[] = {
    {Key::Up, -1, 0, 0},
    {Key::Down, 1, 0, 0},
    {Key::PageUp, 0, -1, 0},
    {Key::PageDown, 0, 1, 0},
    {Key::Home, -kExplainAll, 0, -kExplainAll},
    {Key::End, kExplainAll, 0, 0},
    {Key::Left, 0, 0, -kExplainColumnStep},
    {Key::Right, 0, 0, kExplainColumnStep},
};

ColorMode next_color_mode(ColorMode m) {
  switch (m) {
    case ColorMode::Mono: return ColorMode::Ansi16;
    case ColorMode::Ansi16: return ColorMode::Ansi256;
    case ColorMode::Ansi256: return ColorMode::Truecolor;
    case ColorMode::Truecolor: return ColorMode::Mono;
  }
  return ColorMode::Mono;
}

CellEncoding next_encoding(CellEncoding e) {
  switch (e) {
    case CellEncoding::Glyphs: return CellEncoding::Blocks;
    case CellEncoding::Blocks: return CellEncoding::Quadrants;
    case CellEncoding::Quadrants: return CellEncoding::Sextants;
    case CellEncoding::Sextants: return CellEncoding::Glyphs;
  }
  return CellEncoding::Glyphs;
}

std::string_view color_mode_name(ColorMode m) {
  switch (m) {
    case ColorMode::Mono: return "mono";
    case ColorMode::Ansi16: return "16";
    case ColorMode::Ansi256: return "256";
    case ColorMode::Truecolor: return "truecolor";
  }
  return "?";
}

std::string format_vec(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v.x, v.y, v.z);
  return buf;
}

// The rotation q (world axes) expressed in the frame of `world_from_parent`: the axis is
// carried by the inverse of the linear part (exact for rotations and uniform scales).
Quaternion to_parent_frame(const Quaternion& q, const Transform& world_from_parent) {
  const Vec3 axis = q.vector_part();
  const double s = length(axis);
  if (s == 0.0) return Quaternion::identity();
  const double angle = 2.0 * std::atan2(s, q.w);
  const Vec3 axis_parent = world_from_parent.inverse().apply_vector(axis / s);
  return Quaternion::from_axis_angle(axis_parent, angle);
}

}  // namespace

Viewer::Viewer(Scene scene, const ViewerSettings& settings)
    : scene_(std::move(scene)), initial_camera_(scene_.camera), settings_(settings) {
  rotations_.resize(scene_.nodes.size());
}

void Viewer::resize(int columns, int rows) {
  if (columns == settings_.columns && rows == settings_.rows) return;
  settings_.columns = std::max(columns, 1);
  settings_.rows = std::max(rows, 1);
  press_.reset();
  if (explain_) refresh_explain();  // the window changed, and with it the numbers
  picture_dirty_ = dirty_ = true;
}

void Viewer::set_cell_aspect(double aspect, SettingSource source) {
  settings_.aspect_source = source;
  if (aspect == settings_.cell_aspect) return;
  settings_.cell_aspect = aspect;
  press_.reset();
  if (explain_) refresh_explain();  // the rays through the cells changed
  picture_dirty_ = dirty_ = true;
}

Window Viewer::cell_window() const {
  const Camera camera(scene_.camera);
  RenderSettings s;
  s.columns = settings_.columns;
  s.rows = picture_rows();
  s.cell_aspect = settings_.cell_aspect;
  return render_window(camera, s);
}

bool Viewer::in_selection(int node) const {
  if (selection_ < 0) return false;
  for (int n = node; n >= 0; n = scene_.nodes[static_cast<size_t>(n)].parent)
    if (n == selection_) return true;
  return false;
}

void Viewer::select(int node) {
  if (node == selection_) return;
  selection_ = node;
  if (node < 0) pick_.reset();
  picture_dirty_ = dirty_ = true;
}

void Viewer::select_parent() {
  if (selection_ < 0) return;
  const int parent = scene_.nodes[static_cast<size_t>(selection_)].parent;
  if (parent >= 0) select(parent);
}

void Viewer::cycle_selection(int step) {
  const int n = static_cast<int>(scene_.nodes.size());
  if (n == 0) return;
  const int start = selection_ < 0 ? (step > 0 ? -1 : 0) : selection_;
  pick_.reset();
  select(((start + step) % n + n) % n);
}

void Viewer::pick(int col, int row) {
  if (col < 0 || row < 0 || col >= settings_.columns || row >= picture_rows()) return;
  clicked_ = std::pair{col, row};  // the outside view draws this cell's ray
  const Camera camera(scene_.camera);
  // The handout's formula: the ray through the centre of cell (col, row) of the window.
  const Ray ray = camera.ray_through(cell_window(), col, row);
  const Interval t_range{std::nextafter(kPrimaryTMin, 1.0), 1e300};
  const std::optional<SceneHit> hit = scene_.intersect(ray, t_range);
  if (!hit) {
    select(-1);
    return;
  }
  const int leaf = hit->node;
  pick_ = PickInfo{leaf, scene_.hit_name(*hit), hit->hit.t, hit->hit.point, hit->hit.normal};
  // A second click on a part of the selection goes one group up.
  if (in_selection(leaf)) {
    const int parent = scene_.nodes[static_cast<size_t>(selection_)].parent;
    select(parent >= 0 ? parent : selection_);
  } else {
    select(leaf);
  }
  dirty_ = true;  // the status line changed even when the selection did not
}

Viewer::UserRotation& Viewer::user_rotation(int node) {
  std::optional<UserRotation>& r = rotations_[static_cast<size_t>(node)];
  if (!r) {
    // The pivot is the node's centre when first turned, fixed from then on in the parent's
    // frame, so turning never moves the object's centre.
    const SceneNode& n = scene_.nodes[static_cast<size_t>(node)];
    const Transform world_from_parent =
        n.parent >= 0 ? scene_.world_from_node(n.parent) : Transform();
    const Point3 pivot = world_from_parent.inverse().apply_point(scene_.world_centre(node));
    r = UserRotation{Quaternion::identity(), pivot, n.parent_from_local};
  }
  return *r;
}

void Viewer::apply_rotation(int node) {
  const UserRotation& r = *rotations_[static_cast<size_t>(node)];
  scene_.nodes[static_cast<size_t>(node)].parent_from_local =
      Transform::rotate_about(r.q, r.pivot) * r.original;
  scene_.update();
  picture_dirty_ = dirty_ = true;
}

void Viewer::rotate_selection(const Quaternion& q_world) {
  if (selection_ < 0) return;
  UserRotation& r = user_rotation(selection_);
  const int parent = scene_.nodes[static_cast<size_t>(selection_)].parent;
  const Transform world_from_parent = parent >= 0 ? scene_.world_from_node(parent) : Transform();
  r.q = (to_parent_frame(q_world, world_from_parent) * r.q).normalized();
  apply_rotation(selection_);
}

void Viewer::rotate_selection_axis(int axis, double angle, bool local) {
  if (selection_ < 0) return;
  Vec3 a;
  a[axis] = 1.0;
  if (local) a = scene_.world_from_node(selection_).apply_vector(a);
  rotate_selection(Quaternion::from_axis_angle(a, angle));
}

void Viewer::orbit_by_cells(int dcol, int drow) {
  CameraSpec& cam = moving_camera();
  cam = orbit(cam, -dcol * kDragDegreesPerCell * kDegree,
                        drow * kDragDegreesPerCell * kDegree * settings_.cell_aspect);
  picture_dirty_ = dirty_ = true;
}

bool Viewer::handle(const Event& event) {
  if (explain_) {
    handle_explain(event);
  } else if (const Binding* b = find_binding(event)) {
    perform(*b);
  } else if (const MouseEvent* m = std::get_if<MouseEvent>(&event)) {
    handle_mouse(*m);
  }
  return dirty_;
}

void Viewer::perform(const Binding& b) {
  const CameraSpec cam = moving_camera();
  const double sign = b.step;
  switch (b.action) {
    case Action::Orbit:
      move_camera(b.axis == 0 ? orbit(cam, sign * kOrbitStep, 0)
                              : orbit(cam, 0, sign * kOrbitStep));
      break;
    case Action::Dolly: move_camera(dolly(cam, b.step > 0 ? kDollyStep : 1.0 / kDollyStep)); break;
    case Action::Pan:
      move_camera(b.axis == 0 ? pan(cam, sign * kPanStep, 0) : pan(cam, 0, sign * kPanStep));
      break;
    case Action::Zoom: move_camera(zoom(cam, b.step > 0 ? kZoomStep : 1.0 / kZoomStep)); break;
    case Action::WheelZoom:
      moving_camera() = zoom(cam, b.step > 0 ? kZoomStep : 1.0 / kZoomStep);
      picture_dirty_ = dirty_ = true;
      break;
    case Action::ResetCamera:
      move_camera(settings_.view == View::Outside ? outside_camera(scene_.camera)
                                                  : initial_camera_);
      break;
    case Action::SelectParent: select_parent(); break;
    case Action::CycleSelection: cycle_selection(b.step); break;
    case Action::Escape:
      if (help_) {
        help_ = false;
        dirty_ = true;
      } else {
        select(-1);
      }
      break;
    case Action::TurnWorld: rotate_selection_axis(b.axis, sign * kRotateStep, false); break;
    case Action::TurnLocal: rotate_selection_axis(b.axis, sign * kRotateStep, true); break;
    case Action::ToggleShadows:
      settings_.shadows = !settings_.shadows;
      picture_dirty_ = dirty_ = true;
      break;
    case Action::NextColorMode:
      settings_.color = next_color_mode(settings_.color);
      picture_dirty_ = dirty_ = true;
      break;
    case Action::NextCells:
      settings_.cells = next_encoding(settings_.cells);
      picture_dirty_ = dirty_ = true;
      break;
    case Action::NextView:
      settings_.view = next_view(settings_.view);
      picture_dirty_ = dirty_ = true;
      break;
    case Action::ToggleStats: settings_.show_stats = !settings_.show_stats; dirty_ = true; break;
    case Action::ToggleHelp: help_ = !help_; dirty_ = true; break;
    case Action::ToggleExplain:
      open_explain();
      break;
    case Action::Repaint: repaint_ = dirty_ = true; break;
    case Action::Quit: quit_ = true; break;
    case Action::Suspend: suspend_ = true; break;
  }
}

// A camera move: the picture is redrawn only when the camera really moved (a zoom at its
// limit, or a reset of an unmoved camera, changes nothing).
void Viewer::move_camera(const CameraSpec& next) {
  CameraSpec& cam = moving_camera();
  const bool same = cam.eye == next.eye && cam.at == next.at &&
                    cam.fov_degrees == next.fov_degrees && cam.distance == next.distance;
  cam = next;
  if (!same) picture_dirty_ = dirty_ = true;
}

// Camera moves turn the second camera in the outside view, the user's in every other.
CameraSpec& Viewer::moving_camera() {
  if (settings_.view != View::Outside) return scene_.camera;
  if (!outside_) outside_ = outside_camera(scene_.camera);
  return *outside_;
}

CameraSpec Viewer::outside_camera_spec() const {
  return outside_ ? *outside_ : outside_camera(scene_.camera);
}

// The left button: a press becomes a click (a pick) on release unless it was dragged; a drag
// turns the selection, or orbits the camera when nothing is selected.
void Viewer::handle_mouse(const MouseEvent& m) {
  if (m.action == MouseAction::Press && m.button == MouseButton::Left) {
    Press p;
    p.col = p.last_col = m.col;
    p.row = p.last_row = m.row;
    if (selection_ >= 0) p.q_at_press = user_rotation(selection_).q;
    press_ = p;
    return;
  }
  if (!press_) return;
  if (m.action == MouseAction::Drag) {
    if (m.col == press_->last_col && m.row == press_->last_row) return;
    press_->dragged = true;
    if (selection_ >= 0) {
      turn_by_drag(m.col, m.row);
    } else {
      orbit_by_cells(m.col - press_->last_col, m.row - press_->last_row);
    }
    press_->last_col = m.col;
    press_->last_row = m.row;
    return;
  }
  if (m.action == MouseAction::Release) {
    const Press p = *press_;
    press_.reset();
    // The outside view's cells are the second camera's: a click there picks nothing.
    if (!p.dragged && settings_.view != View::Outside) pick(p.col, p.row);
  }
}

void Viewer::turn_by_drag(int to_col, int to_row) {
  // Arcball about the selection's pivot as seen on screen: both cells lifted onto a ball as
  // high as the picture, in camera axes (x right, y up, z toward the viewer).
  const Camera camera(scene_.camera);
  UserRotation& r = user_rotation(selection_);
  const int parent = scene_.nodes[static_cast<size_t>(selection_)].parent;
  const Transform world_from_parent = parent >= 0 ? scene_.world_from_node(parent) : Transform();
  double c_col = 0.5 * settings_.columns, c_row = 0.5 * picture_rows();
  if (const auto c = window_cell(world_from_parent.apply_point(r.pivot))) {
    c_col = c->first;
    c_row = c->second;
  }
  const double radius = 0.5 * picture_rows() * settings_.cell_aspect;  // in cell widths
  const auto ball = [&](int col, int row) {
    const Vec3 p = arcball_point((col + 0.5 - c_col) / radius,
                                 -(row + 0.5 - c_row) * settings_.cell_aspect / radius);
    return p.x * camera.u() + p.y * camera.v() + p.z * camera.w();
  };
  const Quaternion drag = arcball_rotation(ball(press_->col, press_->row), ball(to_col, to_row));
  // From the rotation at the press, not from the last event: no accumulated drift.
  r.q = (to_parent_frame(drag, world_from_parent) * press_->q_at_press).normalized();
  apply_rotation(selection_);
}

// Where a world point falls on the picture, in cells (fractions kept), when it is in front of
// the eye: the window formula read backwards, x_j = -d x / z and y_j = -d y / z.
std::optional<std::pair<double, double>> Viewer::window_cell(const Point3& world) const {
  const Window win = cell_window();
  const Point3 p = Camera(scene_.camera).camera_from_world().apply_point(world);
  if (!(p.z < 0.0)) return std::nullopt;
  const double x_j = -win.distance * p.x / p.z;
  const double y_j = -win.distance * p.y / p.z;
  return std::pair{(x_j + 0.5 * win.width) / win.dx, (0.5 * win.height - y_j) / win.dy};
}

void Viewer::report_frame(double frame_ms, std::size_t bytes_sent) {
  stat_ms_ = frame_ms;
  stat_bytes_ = bytes_sent;
}

std::string Viewer::status_line() const {
  std::string s;
  if (selection_ >= 0) {
    s = pick_ && pick_->leaf == selection_ ? pick_->name : scene_.path_name(selection_);
    if (pick_ && in_selection(pick_->leaf)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "  t=%.4f", pick_->t);
      s += buf;
      s += "  P=" + format_vec(pick_->point) + "  N=" + format_vec(pick_->normal);
    } else {
      s += "  centre " + format_vec(scene_.world_centre(selection_));
    }
  } else {
    s = settings_.scene_name + "  ? help  q quit";
  }
  if (settings_.show_stats) {
    // The figures, then the colour mode and aspect in use and where each came from.
    char buf[192];
    std::snprintf(buf, sizeof buf, "  | %.1f ms %llu rays %zu B %s (%s) %s, aspect %.2f (%s)",
                  stat_ms_, static_cast<unsigned long long>(stat_rays_), stat_bytes_,
                  std::string(color_mode_name(settings_.color)).c_str(),
                  std::string(source_name(settings_.color_source)).c_str(),
                  std::string(to_string(settings_.cells)).c_str(), settings_.cell_aspect,
                  std::string(source_name(settings_.aspect_source)).c_str());
    s += buf;
  }
  // A view's scale comes first, where a narrow terminal still shows it.
  if (settings_.view != View::Shaded) s = view_status() + "  | " + s;
  return s;
}

// The view's line: its scale, and in the object view the name of the object under the last
// click (terminals report the mouse only while a button is down).
std::string Viewer::view_status() const {
  if (settings_.view != View::Object || !clicked_) return view_info_.summary;
  const Ray ray = Camera(scene_.camera).ray_through(cell_window(), clicked_->first,
                                                    clicked_->second);
  const std::optional<SceneHit> hit =
      scene_.intersect(ray, {std::nextafter(kPrimaryTMin, 1.0), 1e300});
  return "object: " + (hit ? scene_.hit_name(*hit) : std::string("(background)"));
}

namespace {

// Text cells over the grid: default colours in mono, light on dark otherwise.
void write_text(CellGrid& grid, int col, int row, const std::string& text, int width) {
  const bool mono = grid.mode == ColorMode::Mono;
  const Rgb8 fg = mono ? Rgb8{} : quantize({0.92, 0.92, 0.92}, grid.mode);
  const Rgb8 bg = mono ? Rgb8{} : quantize({0.16, 0.17, 0.24}, grid.mode);
  for (int i = 0; i < width && col + i < grid.cols; ++i) {
    Cell& c = grid.at(col + i, row);
    // ASCII only: the status line and help are written in ASCII.
    const char ch = i < static_cast<int>(text.size()) ? text[static_cast<size_t>(i)] : ' ';
    c.glyph = Glyph((ch >= 0x20 && ch < 0x7f) ? ch : '?');
    c.fg = fg;
    c.bg = bg;
    c.flags = mono ? (cell_flag::kFgDefault | cell_flag::kBgDefault) : 0;
  }
}

}  // namespace

void Viewer::compose_overlay(CellGrid& grid) const {
  write_text(grid, 0, grid.rows - 1, status_line(), grid.cols);
  if (explain_) compose_explain(grid);
  if (!help_) return;
  const std::vector<std::string>& lines = control_help();
  int width = 0;
  for (const std::string& l : lines) width = std::max(width, static_cast<int>(l.size()));
  width = std::min(width + 2, grid.cols);
  const int height = std::min(static_cast<int>(lines.size()) + 2, grid.rows - 1);
  const int left = (grid.cols - width) / 2, top = std::max(0, (grid.rows - 1 - height) / 2);
  for (int i = 0; i < height; ++i) {
    const int li = i - 1;
    const std::string text =
        (li >= 0 && li < static_cast<int>(lines.size())) ? " " + lines[static_cast<size_t>(li)]
                                                         : "";
    write_text(grid, left, top + i, text, width);
  }
}

// The `i` overlay. The cell is the last click's while that click still stands for the
// selection (Tab replaces it), else the selection's centre as seen, else the centre cell:
// the one whose ray the outside view draws before any click.
std::pair<int, int> Viewer::explained_cell() const {
  const int cols = settings_.columns, rows = picture_rows();
  const auto inside = [&](double col, double row) {
    return col >= 0 && row >= 0 && col < cols && row < rows;
  };
  if (clicked_ && inside(clicked_->first, clicked_->second) && (selection_ < 0 || pick_))
    return *clicked_;
  if (selection_ >= 0) {
    const auto c = window_cell(scene_.world_centre(selection_));
    if (c && inside(std::floor(c->first), std::floor(c->second)))
      return {static_cast<int>(std::floor(c->first)), static_cast<int>(std::floor(c->second))};
  }
  return {cols / 2, rows / 2};
}

const std::vector<std::string>& Viewer::explain_lines() const {
  static const std::vector<std::string> none;
  return explain_ ? explain_->lines : none;
}

void Viewer::open_explain() {
  help_ = false;
  press_.reset();
  explain_ = ExplainOverlay{};
  refresh_explain();
  dirty_ = true;
}

// The text `rayterm explain` prints for the cell, with the viewer's camera (moved, and the
// scene's objects as turned), picture size, cell aspect, colour mode and options.
void Viewer::refresh_explain() {
  ExplainRequest r;
  r.scene_label = settings_.scene_name;
  r.columns = settings_.columns;
  r.rows = picture_rows();
  std::tie(r.col, r.row) = explained_cell();
  r.cell_aspect = settings_.cell_aspect;
  r.shadows = settings_.shadows;
  r.color = settings_.color;
  r.spp = settings_.sampling.spp;
  r.adaptive = settings_.sampling.adaptive;
  r.adaptive_max = settings_.sampling.adaptive_max;
  explain_->cell = {r.col, r.row};
  explain_->lines.clear();
  const std::string text = explain_text(explain_cell(scene_, r));
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    explain_->lines.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  scroll_explain(0, 0);  // a smaller window may show more of it
  dirty_ = true;
}

// While the overlay is open it takes the keys: arrows, PageUp/PageDown, Home/End and the
// wheel scroll it, `i` and Esc close it; quit, suspend and repaint still work; the rest
// (clicks included) wait until it is closed.
void Viewer::handle_explain(const Event& event) {
  if (const MouseEvent* m = std::get_if<MouseEvent>(&event)) {
    if (m->button == MouseButton::WheelUp) scroll_explain(-kExplainWheelLines, 0);
    if (m->button == MouseButton::WheelDown) scroll_explain(kExplainWheelLines, 0);
    return;
  }
  if (const Binding* b = find_binding(event)) {
    if (b->action == Action::ToggleExplain || b->action == Action::Escape) {
      explain_.reset();
      dirty_ = true;
      return;
    }
    if (b->action == Action::Quit || b->action == Action::Suspend || b->action == Action::Repaint) {
      perform(*b);
      return;
    }
  }
  const int page = std::max(1, picture_rows() - 1);
  const Key key = std::get<KeyEvent>(event).key;
  for (const ScrollKey& k : kScrollKeys)
    if (k.key == key) scroll_explain(k.lines + k.pages * page, k.columns);
}

// Scrolls by whole lines and columns, no further than the last page and the longest line.
void Viewer::scroll_explain(int lines, int columns) {
  std::size_t longest = 0;
  for (const std::string& l : explain_->lines) longest = std::max(longest, l.size());
  const int last_top = std::max(0, static_cast<int>(explain_->lines.size()) - picture_rows());
  const int last_left = std::max(0, static_cast<int>(longest) - (settings_.columns - 1));
  const int top = std::clamp(explain_->top + lines, 0, last_top);
  const int left = std::clamp(explain_->left + columns, 0, last_left);
  if (top == explain_->top && left == explain_->left) return;
  explain_->top = top;
  explain_->left = left;
  dirty_ = true;
}

// The text over the whole picture, one column of margin, and the status line saying where
// in it the view is and which keys move it.
void Viewer::compose_explain(CellGrid& grid) const {
  const ExplainOverlay& x = *explain_;
  const int rows = grid.rows - 1;
  for (int i = 0; i < rows; ++i) {
    const std::size_t li = static_cast<std::size_t>(x.top + i);
    std::string text = " ";
    const auto left = static_cast<std::size_t>(x.left);
    if (li < x.lines.size() && left < x.lines[li].size()) text += x.lines[li].substr(left);
    write_text(grid, 0, i, text, grid.cols);
  }
  const int total = static_cast<int>(x.lines.size());
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "explain (%d, %d): lines %d-%d of %d%s  arrows PgUp PgDn Home End  i Esc close",
                x.cell.first, x.cell.second, std::min(total, x.top + 1),
                std::min(total, x.top + rows), total, x.left > 0 ? " >" : "");
  write_text(grid, 0, grid.rows - 1, buf, grid.cols);
}

const CellGrid& Viewer::frame() {
  if (picture_dirty_) {
    const Camera camera(scene_.camera);
    RenderSettings rs = settings_.sampling;
    rs.columns = settings_.columns;
    rs.rows = picture_rows();
    rs.cell_aspect = settings_.cell_aspect;
    const SamplesPerCell spc = samples_per_cell(settings_.cells);
    rs.samples_x = spc.sx;
    rs.samples_y = spc.sy;
    rs.shadows = settings_.shadows;
    ViewRequest request{settings_.view, 0, 0, outside_};
    if (clicked_) {
      request.ray_column = clicked_->first;
      request.ray_row = clicked_->second;
    } else {
      request.ray_column = settings_.columns / 2;
      request.ray_row = picture_rows() / 2;
    }
    Image image = render_view(scene_, camera, rs, request, &view_info_, &last_stats_);
    // The selection shows in the shaded picture; the views keep their colours exact.
    if (selection_ >= 0 && settings_.view == View::Shaded) {
      // Tint the selection and outline it where a neighbour sample is not part of it.
      for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
          if (!in_selection(image.node[image.index(x, y)])) continue;
          const bool edge =
              x == 0 || y == 0 || x + 1 == image.width || y + 1 == image.height ||
              !in_selection(image.node[image.index(x - 1, y)]) ||
              !in_selection(image.node[image.index(x + 1, y)]) ||
              !in_selection(image.node[image.index(x, y - 1)]) ||
              !in_selection(image.node[image.index(x, y + 1)]);
          Color& c = image.at(x, y);
          c = edge ? kHighlight : 0.65 * c + 0.35 * kHighlight;
        }
      }
    }
    picture_ = encode_cells(image, settings_.cells, settings_.color, CellOptions{settings_.dither},
                            pool_rows(last_stats_.threads));
    stat_rays_ = last_stats_.primary_rays + last_stats_.shading.shadow_rays;
    ++frames_rendered_;
    picture_dirty_ = false;
  }
  grid_ = CellGrid(settings_.columns, settings_.rows, picture_.encoding, picture_.mode);
  for (int row = 0; row < std::min(picture_.rows, settings_.rows); ++row)
    for (int col = 0; col < std::min(picture_.cols, settings_.columns); ++col)
      grid_.at(col, row) = picture_.at(col, row);
  compose_overlay(grid_);
  dirty_ = false;
  return grid_;
}

}  // namespace rt
