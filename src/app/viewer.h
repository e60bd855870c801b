// The interactive viewer's logic, without a terminal: events in, cell grids out.
//
// The terminal is `columns` x `rows` cells: the picture fills the top rows - 1, the status
// line is the last row. handle() changes the state (camera, selection, rotations, toggles)
// and marks the picture dirty only when something visible changed; frame() renders only
// when dirty. The loop in main.cpp and the event scripts of `render --events` both drive
// this same class, so every interaction can be tested as frames.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/display_choice.h"
#include "input/event.h"
#include "math/quaternion.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/views.h"
#include "scene/scene.h"
#include "terminal/cell_grid.h"
#include "terminal/palette.h"

namespace rt {

struct Binding;

struct ViewerSettings {
  int columns = 80;
  int rows = 24;
  double cell_aspect = kDefaultCellAspect;
  ColorMode color = ColorMode::Mono;
  // Where the aspect and the colour mode came from (display_choice.h), which `f` shows.
  SettingSource aspect_source = SettingSource::Default;
  SettingSource color_source = SettingSource::Environment;
  CellEncoding cells = CellEncoding::Glyphs;
  bool shadows = true;
  bool dither = false;  // ordered dithering in 256 and 16 colours
  bool show_stats = false;
  std::string scene_name = "snowman";
  RenderSettings sampling;  // threads, spp, adaptive (its size fields are not used)
  View view = View::Shaded;  // `v` cycles the debug views (render/views.h)
};

// What the last pick found, shown in the status line.
struct PickInfo {
  int leaf = -1;  // the node that was hit
  std::string name;  // what was hit: the leaf's path, and a mesh part's name after it
  double t = 0.0;
  Point3 point;
  Vec3 normal;
};

class Viewer {
 public:
  Viewer(Scene scene, const ViewerSettings& settings);

  // Applies one input event: a binding of key_bindings.h, or a click or drag of the left
  // button. Returns true when the picture must be redrawn.
  bool handle(const Event& event);
  void resize(int columns, int rows);
  // A new cell aspect, e.g. the terminal's after a resize to another font size.
  void set_cell_aspect(double aspect, SettingSource source);

  bool quit_requested() const { return quit_; }
  bool suspend_requested() { return std::exchange(suspend_, false); }
  // Ctrl+L: the terminal's screen may be garbled; the loop repaints it in full.
  bool repaint_requested() { return std::exchange(repaint_, false); }
  bool dirty() const { return dirty_; }
  void mark_dirty() { dirty_ = true; }

  // The whole screen: picture, selection highlight, status line, help overlay. Renders the
  // scene only when dirty (else returns the cached grid). `frames_rendered` counts renders.
  const CellGrid& frame();
  std::uint64_t frames_rendered() const { return frames_rendered_; }

  // Figures for the statistics line, reported by the loop after a frame is sent; they show
  // from the next frame on (reporting does not itself cause a redraw).
  void report_frame(double frame_ms, std::size_t bytes_sent);

  const Scene& scene() const { return scene_; }
  const CameraSpec& camera() const { return scene_.camera; }
  const ViewerSettings& settings() const { return settings_; }
  int selection() const { return selection_; }
  const std::optional<PickInfo>& pick_info() const { return pick_; }
  std::string status_line() const;
  View view() const { return settings_.view; }
  // The outside view's camera: the second one, placed from the user's until it is turned.
  CameraSpec outside_camera_spec() const;

  // The `i` overlay: the cell it explains (the last click's, else the selection's centre,
  // else the centre cell), its lines (explain_text's), and the first line shown.
  std::pair<int, int> explained_cell() const;
  bool explaining() const { return explain_.has_value(); }
  const std::vector<std::string>& explain_lines() const;
  int explain_scroll() const { return explain_ ? explain_->top : 0; }

  // Actions, also reachable from keys and the mouse (public for the tests).
  void pick(int col, int row);         // the handout's window formula at that cell's centre
  void select(int node);               // -1 clears
  void select_parent();                // `g`
  void cycle_selection(int step);      // Tab / BackTab
  // Turns the selection by q (world axes) about its fixed pivot, composing without drift.
  void rotate_selection(const Quaternion& q_world);
  // Turns the selection by `angle` about its own local axis (0 x, 1 y, 2 z) or a world axis.
  void rotate_selection_axis(int axis, double angle, bool local);

 private:
  // A user rotation of one node, kept as a unit quaternion in its parent's frame about a
  // pivot fixed in that frame; the node's transform is rebuilt from it each time, so many
  // small rotations never drift: parent_from_local = T_back · Q · T_go · file transform.
  struct UserRotation {
    Quaternion q;        // in the parent's frame
    Point3 pivot;        // in the parent's frame
    Transform original;  // the node's own transform as loaded
  };

  int picture_rows() const { return settings_.rows > 1 ? settings_.rows - 1 : 1; }
  Window cell_window() const;  // one sample per cell: the picking window
  UserRotation& user_rotation(int node);
  void apply_rotation(int node);
  void perform(const Binding& binding);
  void move_camera(const CameraSpec& next);
  CameraSpec& moving_camera();  // the user's, or in the outside view the second camera
  std::string view_status() const;
  void handle_mouse(const MouseEvent& m);
  void turn_by_drag(int to_col, int to_row);  // the arcball, from the press to this cell
  void orbit_by_cells(int dcol, int drow);
  void compose_overlay(CellGrid& grid) const;
  std::optional<std::pair<double, double>> window_cell(const Point3& world) const;
  void open_explain();
  void refresh_explain();
  void handle_explain(const Event& event);
  void scroll_explain(int lines, int columns);
  void compose_explain(CellGrid& grid) const;
  bool in_selection(int node) const;

  Scene scene_;
  CameraSpec initial_camera_;
  ViewerSettings settings_;
  int selection_ = -1;
  std::optional<PickInfo> pick_;
  std::vector<std::optional<UserRotation>> rotations_;  // by node

  // Mouse state: a left press becomes a click on release unless it was dragged.
  struct Press {
    int col = 0, row = 0;    // where the button went down
    int last_col = 0, last_row = 0;
    bool dragged = false;
    Quaternion q_at_press;   // the selection's rotation when the drag began
  };
  std::optional<Press> press_;

  // The debug views: the outside view's own camera once turned, the last clicked cell (its
  // ray is the one drawn; none: the centre), and the scale of the last picture.
  std::optional<CameraSpec> outside_;
  std::optional<std::pair<int, int>> clicked_;
  ViewInfo view_info_;

  // The open `i` overlay: the explanation's lines and how far they are scrolled.
  struct ExplainOverlay {
    std::pair<int, int> cell;
    std::vector<std::string> lines;
    int top = 0;   // the first line shown
    int left = 0;  // the first column shown
  };
  std::optional<ExplainOverlay> explain_;

  bool help_ = false;
  bool quit_ = false;
  bool suspend_ = false;
  bool repaint_ = false;
  bool dirty_ = true;
  std::uint64_t frames_rendered_ = 0;
  CellGrid grid_;
  CellGrid picture_;  // the last rendered picture, before the status line and overlay
  bool picture_dirty_ = true;
  RenderStats last_stats_;
  double stat_ms_ = 0.0;
  std::uint64_t stat_rays_ = 0;
  std::size_t stat_bytes_ = 0;
};

}  // namespace rt
