// mujoco_world: the simulated table, object and gripper.
#include <aom/world.hpp>

#include "decor.hpp"
#include "sim_world.hpp"

namespace aom::sim {

namespace {

class ObjectTruth final : public GroundTruth {
 public:
  ObjectTruth(const Physics& physics, const ObjectModel& object) : physics_(physics), object_(object) {}
  Pose3 objectPose() const override { return physics_.objectPose(); }
  TriangleMesh objectMesh() const override {
    TriangleMesh mesh;
    mesh.vertices = object_.mesh.positions;
    mesh.faces = object_.mesh.faces;
    return mesh;
  }
  std::string objectName() const override { return object_.name; }

 private:
  const Physics& physics_;
  const ObjectModel& object_;
};

ObjectModel loadObject(const std::string& spec) {
  const std::string prefix = "mesh:";
  if (spec.rfind(prefix, 0) == 0) return loadMeshObject(spec.substr(prefix.size()));
  return generateObject(spec);
}

Eigen::Vector3d vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

class MujocoWorld final : public World, public SimWorld {
 public:
  static constexpr const char* kSummary = "MuJoCo table, object and floating parallel-jaw gripper (contacts only)";

  static ParamSchema parameters() {
    ParamSchema s;
    s.text("object", "milk_box_blue",
           "a generated object (milk_box_blue, soup_can, spray_bottle, cereal_box) or mesh:PATH to an OBJ/PLY "
           "(relative paths from the working folder)");
    s.real("mass", 0.0, "kg", "object mass; 0 = the object's default").range(0.0, 20.0);
    s.real("object_friction", 0.5, "", "sliding friction of the object").range(0.01, 3.0);
    s.reals("object_start", {0.0, 0.0, 0.0}, "m, m, deg", "object position x, y on the table and yaw").elements(3);
    s.reals("table_size", {1.2, 0.8}, "m", "table top x, y").range(0.2, 5.0).elements(2);
    s.real("table_height", 0.75, "m", "table top above the floor").range(0.2, 2.0);
    s.real("table_friction", 0.4, "", "sliding friction of the table top").range(0.01, 3.0);
    s.integer("paper_sheets", 5, "", "colourful paper sheets on the table, landmarks for the camera").range(0, 20);
    s.real("gripper_max_opening", 0.15, "m", "widest finger opening (the Barrett hand spans 0.15 m)").range(0.02, 0.4);
    s.real("gripper_force_limit", 40.0, "N", "force limit of each finger").range(1.0, 500.0);
    s.reals("gripper_finger", {0.09, 0.025, 0.012}, "m", "finger length, width and thickness").range(0.002, 0.3).elements(3);
    s.reals("gripper_park", {0.15, -0.55, 0.45}, "m", "where the gripper waits between actions").elements(3);
    s.real("timestep", 0.002, "s", "physics time step").range(0.0002, 0.01);
    s.real("friction_jitter", 0.0, "", "friction scaled by U(1-j, 1+j) per seed (robustness runs)").range(0.0, 0.9);
    s.real("settle_seconds", 2.0, "s", "longest settling time before the first frame").range(0.0, 30.0);
    // A ChArUco board for `aom calibrate` (defaults: configs/boards/charuco_board.yaml).
    s.flag("calibration_board", false, "lay a ChArUco calibration board on the table (for aom calibrate)");
    s.integers("board_squares", {5, 4}, "", "board squares along its x and y").range(3, 30).elements(2);
    s.real("board_square", 0.045, "m", "board square side (whole millimetres)").range(0.005, 0.5);
    s.real("board_marker", 0.034, "m", "ArUco marker side, less than the square").range(0.003, 0.5);
    s.choice("board_dictionary", "DICT_4X4_50", arucoDictionaries(), "ArUco dictionary of the board's markers");
    s.reals("board_pose", {-0.2, 0.0, -90.0}, "m, m, deg",
            "board centre x, y on the table and the direction of its x axis (squares along x) from +x")
        .elements(3);
    s.real("board_height", 0.0002, "m", "the board's printed surface above the table top").range(0.0, 0.05);
    // White sheets of known size at known places, for `aom calibrate --sheets` (configs/boards/landmark_sheets.yaml).
    s.reals("landmark_sheets", {}, "m, m, deg, m, m",
            "white sheets on the table, five numbers each: centre x, y, yaw of the first side from +x, its "
            "length, the other side's length (A4 first side 0.21, other 0.297)");
    // Test hooks: the world moves the object itself, as a person or a slipping
    // object might, while the arm reports that its action went as planned.
    s.choice("test_disturbance", "none", {"none", "tip", "off_table"},
             "test hook: after the chosen arm action the object is tipped onto a neighbouring face (a quarter turn "
             "about the table's test_disturbance_axis) or put off the table; none in modelling runs");
    s.choice("test_disturbance_axis", "x", {"x", "y"}, "test hook: the table axis a tip turns the object about");
    s.choice("test_disturbance_on", "push", {"push", "support_change"}, "test hook: the kind of action it follows");
    s.integer("test_disturbance_after", 1, "", "test hook: the number of that kind of action it follows, from 1")
        .range(1, 100000);
    return s;
  }

  void afterArmAction(bool support_change) override {
    int& seen = support_change ? support_changes_seen_ : pushes_seen_;
    ++seen;
    if (disturbance_ == "none" || support_change != disturb_on_support_change_ || seen != disturb_after_) return;
    if (disturbance_ == "tip") {
      tipObject(disturb_axis_ == "x" ? 0.0 : M_PI / 2, 1.0);
    } else {
      Pose3 T = physics_->objectPose();
      T.translation() = Eigen::Vector3d(0.0, -(physics_->config().table_size.y() / 2 + 0.4), -0.3);
      physics_->placeObject(T);
      physics_->settle(2.0);
    }
    log().warn("test_disturbance: the object was " + std::string(disturbance_ == "tip" ? "tipped onto another face" : "put off the table") +
               " after " + (support_change ? "support change " : "push ") + std::to_string(seen));
  }

  void nudgeObject(const Eigen::Vector2d& shift_W, double yaw_rad) override {
    const Pose3 T = physics_->objectPose();
    const Eigen::Vector3d centre = T * object_.bounds().center().cast<double>();
    Pose3 moved = Pose3::Identity();
    moved.translation() = Eigen::Vector3d(shift_W.x(), shift_W.y(), 0.0) + centre;
    moved.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Pose3 to_origin = Pose3::Identity();
    to_origin.translation() = -centre;
    Pose3 placed = moved * to_origin * T;
    placed.translation().z() += 0.001;  // lifted a hair so that it does not start in the table
    physics_->placeObject(placed);
    physics_->settle(2.0);
  }

  void tipObject(double axis_angle_rad, double direction) override {
    Pose3 T = physics_->objectPose();
    const Eigen::Vector3d centre = T * object_.bounds().center().cast<double>();
    const Eigen::Vector3d axis(std::cos(axis_angle_rad), std::sin(axis_angle_rad), 0.0);
    const Eigen::Matrix3d R = Eigen::AngleAxisd((direction < 0 ? -1.0 : 1.0) * M_PI / 2, axis).toRotationMatrix();
    T.linear() = R * T.linear();
    T.translation() = centre - T.linear() * object_.bounds().center().cast<double>();
    standOnTable(T, 0.002);
    physics_->placeObject(T);
    physics_->settle(2.0);
  }

  void dropObject(double height, double tumble_rad, double axis_angle_rad) override {
    Pose3 T = physics_->objectPose();
    const Eigen::Vector3d centre = T * object_.bounds().center().cast<double>();
    const Eigen::Vector3d axis(std::cos(axis_angle_rad), std::sin(axis_angle_rad), 0.0);
    T.linear() = Eigen::AngleAxisd(tumble_rad, axis).toRotationMatrix() * T.linear();
    T.translation() = centre - T.linear() * object_.bounds().center().cast<double>();
    standOnTable(T, std::max(0.002, height));
    physics_->placeObject(T);
    physics_->settle(3.0);
  }

  Physics& physics() override { return *physics_; }
  const ObjectModel& object() const override { return object_; }
  std::shared_ptr<const Texture> objectTexture() const override { return texture_; }
  const std::vector<Decor>& decor() const override { return decor_; }

  void attachRobot(const RobotConfig& robot, const std::function<void(Physics&)>& prepare) override {
    if (physics_->hasRobot())
      throw ConfigError("world", "this mujoco_world already has a robot; give each mjcf_arm its own world");
    PhysicsConfig config = physics_->config();
    config.robot = robot;
    // The truth refers to the physics: replace both together.
    auto physics = std::make_unique<Physics>(config, object_);
    prepare(*physics);
    physics->settle(settle_seconds_);
    physics_ = std::move(physics);
    truth_ = std::make_unique<ObjectTruth>(*physics_, object_);
    log().info("robot " + robot.mjcf_path + " composed into the world; object settled again after " +
               std::to_string(physics_->time()) + " s");
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    object_ = loadObject(params.text("object"));
    texture_ = std::make_shared<Texture>(object_.texture);
    PhysicsConfig config;
    config.table_size = {params.reals("table_size")[0], params.reals("table_size")[1]};
    config.table_height = params.real("table_height");
    config.table_friction = params.real("table_friction");
    config.object_friction = params.real("object_friction");
    config.object_mass = params.real("mass") > 0.0 ? params.real("mass") : object_.default_mass_kg;
    const auto& start = params.reals("object_start");
    config.object_start = {start[0], start[1], start[2] * M_PI / 180.0};
    config.timestep = params.real("timestep");
    config.friction_jitter = params.real("friction_jitter");
    config.seed = context.seed();
    config.gripper.max_opening = params.real("gripper_max_opening");
    config.gripper.force_limit = params.real("gripper_force_limit");
    config.gripper.finger_length = params.reals("gripper_finger")[0];
    config.gripper.finger_width = params.reals("gripper_finger")[1];
    config.gripper.finger_thickness = params.reals("gripper_finger")[2];
    config.gripper_park = Pose3(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));  // fingers down
    config.gripper_park.translation() = vector3(params.reals("gripper_park"));
    checkFitsOnTable(config);

    physics_ = std::make_unique<Physics>(config, object_);
    truth_ = std::make_unique<ObjectTruth>(*physics_, object_);
    std::mt19937_64 rng(context.seed());
    DecorConfig decor;
    decor.table_size = config.table_size;
    decor.table_height = config.table_height;
    decor.sheets = int(params.integer("paper_sheets"));
    decor.keep_clear_centre = {start[0], start[1]};
    decor.keep_clear_radius = 0.5 * object_.bounds().sizes().head<2>().norm();
    if (params.flag("calibration_board")) decor.board = readBoard(params, decor);
    decor.landmark_sheets = readLandmarkSheets(params.reals("landmark_sheets"), decor);
    decor_ = makeDecor(decor, rng);
    settle_seconds_ = params.real("settle_seconds");
    disturbance_ = params.text("test_disturbance");
    disturb_on_support_change_ = params.text("test_disturbance_on") == "support_change";
    disturb_after_ = int(params.integer("test_disturbance_after"));
    disturb_axis_ = params.text("test_disturbance_axis");
    physics_->settle(settle_seconds_);
    log().info("object '" + object_.name + "' (" + object_.source + ") settled after " +
               std::to_string(physics_->time()) + " s of simulated time");
  }

  void doAdvance(double seconds) override { physics_->advance(seconds); }
  double doTime() const override { return physics_->time(); }
  const GroundTruth* doGroundTruth() const override { return truth_.get(); }
  void onSaveState(StateWriter& out) const override {
    physics_->saveState(out);
    out.put(pushes_seen_), out.put(support_changes_seen_);
  }
  void onRestoreState(StateReader& in) override {
    physics_->restoreState(in);
    in.get(pushes_seen_), in.get(support_changes_seen_);
  }

 private:
  /// `landmark_sheets` as sheets, checked: five numbers each, sides in (0, 1] m, centres on the table.
  static std::vector<LandmarkSheet> readLandmarkSheets(const std::vector<double>& values, const DecorConfig& decor) {
    if (values.size() % 5 != 0)
      throw ConfigError("landmark_sheets", std::to_string(values.size()) + " numbers are not five per sheet; give x, y, " +
                                               "yaw_deg, first side, other side for each sheet, e.g. [0.3, 0.2, 10, "
                                               "0.21, 0.297]");
    std::vector<LandmarkSheet> sheets;
    for (std::size_t i = 0; i < values.size(); i += 5) {
      LandmarkSheet sheet;
      sheet.centre = {values[i], values[i + 1]};
      sheet.yaw_deg = values[i + 2];
      sheet.size = {values[i + 3], values[i + 4]};
      const std::string which = "sheet " + std::to_string(i / 5 + 1);
      if (!(sheet.size.array() > 0.0).all() || !(sheet.size.array() <= 1.0).all())
        throw ConfigError("landmark_sheets", which + " has sides " + std::to_string(sheet.size.x()) + " x " +
                                                 std::to_string(sheet.size.y()) + " m; each side must lie in (0, 1] m");
      if (std::abs(sheet.centre.x()) > decor.table_size.x() / 2 || std::abs(sheet.centre.y()) > decor.table_size.y() / 2)
        throw ConfigError("landmark_sheets", which + " is centred at (" + std::to_string(sheet.centre.x()) + ", " +
                                                 std::to_string(sheet.centre.y()) +
                                                 ") m, off the table; put its centre on the table top");
      sheets.push_back(sheet);
    }
    return sheets;
  }

  /// The board's parameters, checked: marker inside its square, board on the table, not under the object.
  CharucoBoard readBoard(const Params& params, const DecorConfig& decor) const {
    CharucoBoard board;
    board.squares_x = int(params.integers("board_squares")[0]);
    board.squares_y = int(params.integers("board_squares")[1]);
    board.square = params.real("board_square");
    board.marker = params.real("board_marker");
    board.dictionary = params.text("board_dictionary");
    board.centre = {params.reals("board_pose")[0], params.reals("board_pose")[1]};
    board.yaw_deg = params.reals("board_pose")[2];
    board.height = params.real("board_height");
    if (board.marker >= board.square)
      throw ConfigError("board_marker", "the marker (" + std::to_string(board.marker) + " m) must be smaller than its square (" +
                                            std::to_string(board.square) + " m)");
    // The board's corners (with its white margin of half a square) on the table and clear of the object.
    const Pose3 T_W_B = boardPose(board);
    const double m = board.square / 2, w = board.squares_x * board.square, h = board.squares_y * board.square;
    for (const Eigen::Vector3d& corner : {Eigen::Vector3d(-m, -m, 0), Eigen::Vector3d(w + m, -m, 0),
                                          Eigen::Vector3d(w + m, h + m, 0), Eigen::Vector3d(-m, h + m, 0)}) {
      const Eigen::Vector3d p = T_W_B * corner;
      if (std::abs(p.x()) > decor.table_size.x() / 2 || std::abs(p.y()) > decor.table_size.y() / 2)
        throw ConfigError("board_pose", "the board reaches beyond the table at (" + std::to_string(p.x()) + ", " +
                                            std::to_string(p.y()) + ") m; move it (board_pose) or shrink it (board_square)");
    }
    // The object's footprint where it starts (its bounds turned by the start yaw) must not touch
    // the board (with its margin): no separating axis between the two rectangles means overlap.
    const Eigen::AlignedBox3f bounds = object_.bounds();
    const double yaw = params.reals("object_start")[2] * M_PI / 180.0;
    const Eigen::Rotation2Dd turn(yaw);
    std::vector<Eigen::Vector2d> object, sheet;
    for (const auto& [a, b] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
      const Eigen::Vector2d local(a ? bounds.max().x() : bounds.min().x(), b ? bounds.max().y() : bounds.min().y());
      object.push_back(decor.keep_clear_centre + turn * local);
      sheet.push_back((T_W_B * Eigen::Vector3d(a ? w + m : -m, b ? h + m : -m, 0)).head<2>());
    }
    const auto separated = [](const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q) {
      for (std::size_t i = 0; i < 4; ++i) {
        const Eigen::Vector2d edge = p[(i + 1) % 4] - p[i], axis(-edge.y(), edge.x());
        double p_lo = 1e9, p_hi = -1e9, q_lo = 1e9, q_hi = -1e9;
        for (const auto& x : p) p_lo = std::min(p_lo, axis.dot(x)), p_hi = std::max(p_hi, axis.dot(x));
        for (const auto& x : q) q_lo = std::min(q_lo, axis.dot(x)), q_hi = std::max(q_hi, axis.dot(x));
        if (p_hi < q_lo || q_hi < p_lo) return true;
      }
      return false;
    };
    if (!separated(object, sheet) && !separated(sheet, object))
      throw ConfigError("board_pose", "the board (with its white margin) would lie under the object, which starts at (" +
                                          std::to_string(decor.keep_clear_centre.x()) + ", " +
                                          std::to_string(decor.keep_clear_centre.y()) +
                                          ") m; move the board (board_pose) or the object (object_start)");
    return board;
  }

  void checkFitsOnTable(const PhysicsConfig& config) const {
    const Eigen::Vector3f size = object_.bounds().sizes();
    const double footprint = std::hypot(size.x(), size.y()) / 2;
    const Eigen::Vector2d xy = config.object_start.head<2>();
    if ((xy.cwiseAbs().array() + footprint > config.table_size.array() / 2).any())
      throw ConfigError("object", "'" + object_.name + "' (" + std::to_string(size.x()) + " x " + std::to_string(size.y()) +
                                      " m) at (" + std::to_string(xy.x()) + ", " + std::to_string(xy.y()) +
                                      ") does not fit on the table; enlarge table_size or move object_start");
  }

  /// Moves T along z so that the object's lowest vertex stands `clearance` above the table.
  void standOnTable(Pose3& T, double clearance) const {
    double lowest = 1e9;
    for (const Eigen::Vector3f& v : object_.mesh.positions) lowest = std::min(lowest, (T * v.cast<double>()).z());
    T.translation().z() += clearance - lowest;
  }

  ObjectModel object_;
  std::shared_ptr<Texture> texture_;
  std::unique_ptr<Physics> physics_;
  std::unique_ptr<ObjectTruth> truth_;
  std::vector<Decor> decor_;
  double settle_seconds_ = 2.0;
  std::string disturbance_ = "none";
  bool disturb_on_support_change_ = false;
  int disturb_after_ = 1;
  std::string disturb_axis_ = "x";
  int pushes_seen_ = 0, support_changes_seen_ = 0;  ///< arm actions so far, for the test disturbance
};

}  // namespace

SimWorld& simWorldOf(World& world, const std::string& key, const std::string& id) {
  // Same library: RTTI is shared, so the cross-cast finds mujoco_world's scene.
  if (auto* sim = dynamic_cast<SimWorld*>(&world)) return *sim;
  throw ConfigError(key, "'" + id + "' is not a mujoco_world; the simulated devices need one");
}

AOM_PLUGIN(world, MujocoWorld, "mujoco_world")

}  // namespace aom::sim
