#include "keys.h"

#include <stdexcept>

#include "renderer/io/json.h"

namespace kaiten::scenes {

namespace {

KeySpec num(std::string_view n, double lo, double hi) { return {n, KeyKind::Number, lo, hi}; }
KeySpec whole(std::string_view n, double lo, double hi) { return {n, KeyKind::Integer, lo, hi}; }
KeySpec flag(std::string_view n) { return {n, KeyKind::Boolean}; }
KeySpec str(std::string_view n) { return {n, KeyKind::String}; }
KeySpec text(std::string_view n) { return {n, KeyKind::Text}; }
KeySpec color(std::string_view n) { return {n, KeyKind::Color}; }
KeySpec choice(std::string_view n, std::vector<std::string_view> words) { return {n, KeyKind::Choice, -1e300, 1e300, std::move(words)}; }
KeySpec nums(std::string_view n, int count, double lo = -1e9, double hi = 1e9) {
  return {.name = n, .kind = KeyKind::Numbers, .lo = lo, .hi = hi, .items_min = count, .items_max = count};
}
KeySpec point(std::string_view n) { return {.name = n, .kind = KeyKind::Numbers, .lo = -1e9, .hi = 1e9, .items_min = 2, .items_max = 3}; }  // [x, y] on a plane
KeySpec names(std::string_view n) { return {n, KeyKind::Names}; }
KeySpec table(std::string_view n, std::string_view of) { return {.name = n, .kind = KeyKind::Table, .of = of}; }
KeySpec tables(std::string_view n, std::string_view of) { return {.name = n, .kind = KeyKind::Tables, .of = of}; }
KeySpec any(std::string_view n) { return {n, KeyKind::Any}; }

const std::vector<std::string_view> kEuler = {"quat", "axis", "angle", "euler", "convention"};

std::vector<KeySpec> rotation_keys() { return {nums("quat", 4), nums("axis", 3), num("angle", -1e9, 1e9), nums("euler", 3), str("convention")}; }

std::vector<TableSpec> make_tables() {
  std::vector<TableSpec> t = {
      {"",
       {names("include"), table("figure", "figure"), table("canvas", "canvas"), table("timeline", "timeline"), table("layout", "layout"),
        tables("panel", "panel"), tables("light", "light"), {.name = "material", .kind = KeyKind::TableOf, .of = "material"},
        tables("object", "object"), tables("track", "track"), table("marks", "marks"), tables("overlay", "overlay")}},
      {"figure", {text("title"), text("summary"), text("article"), num("poster", 0, 1), text("takeaway"), table("still", "figure.still")}},
      {"figure.still",
       {num("at", 0, 1), any("ghosts"), text("caption"), names("objects"), num("opacity", 0.02, 1), flag("numbers"), flag("steps"), text("step")}},
      {"object.still",
       {any("ghosts"), num("opacity", 0.02, 1), flag("numbers"), flag("turns"), color("color"), flag("steps"), text("step")}},
      {"still.ghost", {num("t", 0, 1), table("rotation", "rotation"), nums("shift", 3), color("color"), text("step")}},
      {"canvas", {nums("size", 2, 1, 16384), {"background", KeyKind::Color, -1e300, 1e300, {"transparent"}}, whole("samples", 1, 8),
                  choice("encoding", {"srgb", "raw"}), choice("look", {"technical", "studio", "flat"}), str("print"), num("dpi", 10, 10000), flag("shadows")}},
      {"timeline", {whole("frames", 1, 1000000), num("fps", 1e-3, 1000), num("duration", 1e-6, 1e6)}},
      {"layout", {whole("rows", 1, 16), whole("cols", 1, 16), text("caption")}},
      {"marks", {choice("inside", {"as_hidden", "pierced"})}},
      {"panel",
       {str("name"), text("title"), color("background"), table("camera", "camera"),
        choice("kind", {"view", "plot", "plane"}),
        choice("quantity", {"angular_speed", "angle_from_start", "angle_to_end", "deviation", "travelled"}), names("objects"),
        tables("series", "panel.series"), tables("lines", "panel.lines"), choice("x_scale", {"linear", "log"}),
        choice("y_scale", {"linear", "log"}), nums("x_range", 2, -1e15, 1e15), nums("y_range", 2, -1e15, 1e15), any("x_ticks"), any("y_ticks"),
        nums("range", 4, -1e6, 1e6), num("grid", 0, 1e6), flag("ticks"), flag("axes"), text("x_label"), text("y_label"), flag("unit_circle"),
        choice("key", {"top-left", "top-right", "bottom-left", "bottom-right"}), table("still_camera", "camera"), any("ground")}},
      {"panel.series",
       {text("label"), any("points"), color("color"), num("width", 0.1, 100), any("dash"), flag("marks"), flag("values"), whole("decimals", 0, 12)}},
      {"panel.lines", {num("x", -1e15, 1e15), num("y", -1e15, 1e15), text("label"), color("color"), num("width", 0.1, 100), any("dash")}},
      {"camera",
       {choice("projection", {"perspective", "orthographic"}), nums("eye", 3), nums("target", 3), nums("up", 3), num("fov", 1, 179),
        num("half_height", 1e-6, 1e6), num("near", 1e-6, 1e6), num("far", 1e-6, 1e9), nums("orbit", 3, -1e6, 1e6), any("fit"),
        num("margin", 0, 10), str("gltf"), any("node"), str("track"), choice("interpolation", {"slerp", "nlerp", "squad", "euler", "file"}),
        str("convention"), choice("arc", {"short", "long"}), choice("easing", {"linear", "in", "out", "in-out"}), table("turn", "camera.turn"),
        nums("dolly", 2, 1e-3, 1e3)}},
      {"camera.turn", {nums("axis", 3), num("angle", -1e6, 1e6)}},
      {"light", {choice("kind", {"directional", "point"}), nums("direction", 3), nums("position", 3), color("color"), choice("follow", {"world", "camera"}),
                 flag("shadow")}},
      {"panel.ground", {color("color"), num("y", -1e9, 1e9)}},
      {"material",
       {color("color"), choice("shading", {"unlit", "flat", "gouraud", "phong"}), num("ambient", 0, 1), num("diffuse", 0, 1),
        num("specular", 0, 1), num("shininess", 1, 1000), flag("vertex_colors"), num("checker", 0, 1000), color("checker_color")}},
      {"track", {str("name"), tables("keys", "track.key"), str("gltf"), any("animation"), any("node")}},
      {"track.key", {num("t", 0, 1), nums("quat", 4), nums("axis", 3), num("angle", -1e9, 1e9), nums("euler", 3), str("convention")}},
      {"rotation", rotation_keys()},
      {"object",
       {str("name"), choice("shape", {"cube", "axis_cube", "none", "sphere", "torus", "cylinder", "cone", "arrow", "plane", "obj", "gltf", "model"}), str("file"),
        flag("center"), choice("normals", {"file", "recompute", "flip"}), choice("up", {"y", "z"}), num("size", 1e-6, 1e6), num("radius", 1e-6, 1e6), num("tube", 1e-6, 1e6), num("height", 1e-6, 1e6), any("segments"),
        num("length", 1e-6, 1e6), num("shaft_radius", 1e-6, 1e6), num("head_radius", 1e-6, 1e6), num("head_length", 1e-6, 1e6),
        whole("cells", 1, 1448), str("panel"), nums("position", 3), any("scale"), any("material"), choice("cull", {"back", "front", "none"}),
        str("parent"), str("track"), choice("interpolation", {"slerp", "nlerp", "squad", "euler", "file"}), str("convention"),
        choice("arc", {"short", "long"}), choice("easing", {"linear", "in", "out", "in-out"}), table("rotation", "rotation"), text("label"),
        table("still", "object.still")}},
      {"overlay",
       {choice("kind", {"trail", "axes", "arrow", "line", "point", "label", "text", "arc", "gimbal", "ghost"}), str("name"), names("for"),
        str("panel"), str("object"), point("point"), point("from"), point("to"), num("length", 1e-6, 1e6), num("radius", 1e-9, 1e9),
        str("convention"), color("color"), num("width", 0.1, 100), num("opacity", 0, 1), flag("on_top"), text("text"), nums("at", 2),
        num("size", 1, 1000), choice("align", {"left", "center", "right"}), whole("samples", 2, 100000), nums("dash", 2, 0.5, 1000),
        num("dot", 0.5, 200), nums("offset", 2, -1e4, 1e4), point("point_onto"), point("from_onto"), point("to_onto"), num("halo", 0, 20),
        choice("hidden", {"dashed", "faded", "hidden"}), choice("inside", {"as_hidden", "pierced"}), choice("quaternion", {"wx", "wy", "wz"}),
        whole("marks", 2, 10000), flag("dots"), flag("spokes"), flag("head"), num("t", 0, 1), nums("shift", 3), num("tail", 0, 1), text("key"),
        choice("map", {"lonlat"}), choice("show", {"both", "still", "frames"}), flag("long"), flag("leader"), num("ring", 0, 200),
        choice("angles", {"interpolated", "decomposed"})}},
  };
  return t;
}

void add_value(Json& j, const KeySpec& k) {
  const auto ranged = [&](const char* type) {
    Json v = Json::object().set("type", type);
    if (k.lo > -1e299) v.set("minimum", k.lo);
    if (k.hi < 1e299) v.set("maximum", k.hi);
    return v;
  };
  const auto ref = [](std::string_view of) { return Json::object().set("$ref", "#/definitions/" + std::string(of)); };
  switch (k.kind) {
    case KeyKind::Number: j = ranged("number"); break;
    case KeyKind::Integer: j = ranged("integer"); break;
    case KeyKind::Boolean: j = Json::object().set("type", "boolean"); break;
    case KeyKind::String: j = Json::object().set("type", "string"); break;
    case KeyKind::Text:
      j = Json::object().set("anyOf", Json::array()
                                          .push(Json::object().set("type", "string"))
                                          .push(Json::object()
                                                    .set("type", "object")
                                                    .set("propertyNames", Json::object().set("pattern", "^[a-z][a-z]$"))
                                                    .set("additionalProperties", Json::object().set("type", "string"))));
      break;
    case KeyKind::Color: {  // a colour, or one of the words it also takes (canvas.background's "transparent")
      Json forms = Json::array();
      forms.push(Json::object().set("type", "string").set("pattern", "^#[0-9a-fA-F]{6}$"))
          .push(Json::object()
                    .set("type", "array")
                    .set("items", Json::object().set("type", "number").set("minimum", 0).set("maximum", 1))
                    .set("minItems", 3)
                    .set("maxItems", 3));
      if (!k.words.empty()) {
        Json words = Json::array();
        for (std::string_view w : k.words) words.push(std::string(w));
        forms.push(Json::object().set("enum", std::move(words)));
      }
      j = Json::object().set("anyOf", std::move(forms));
      break;
    }
    case KeyKind::Choice: {
      Json words = Json::array();
      for (std::string_view w : k.words) words.push(std::string(w));
      j = Json::object().set("enum", std::move(words));
      break;
    }
    case KeyKind::Numbers:
      j = Json::object().set("type", "array").set("items", ranged("number")).set("minItems", k.items_min).set("maxItems", k.items_max);
      break;
    case KeyKind::Names:
      j = Json::object().set("anyOf", Json::array()
                                          .push(Json::object().set("type", "string"))
                                          .push(Json::object().set("type", "array").set("items", Json::object().set("type", "string"))));
      break;
    case KeyKind::Table: j = ref(k.of); break;
    case KeyKind::Tables: j = Json::object().set("type", "array").set("items", ref(k.of)); break;
    case KeyKind::TableOf: j = Json::object().set("type", "object").set("additionalProperties", ref(k.of)); break;
    case KeyKind::Any: j = Json::object(); break;
  }
}

Json table_schema(const TableSpec& t) {
  Json properties = Json::object();
  for (const KeySpec& k : t.keys) {
    Json v;
    add_value(v, k);
    properties.set(std::string(k.name), std::move(v));
  }
  return Json::object().set("type", "object").set("properties", std::move(properties)).set("additionalProperties", false);
}

}  // namespace

const std::vector<std::string_view> kOverlayCommonKeys = {"kind", "name", "panel", "object", "color", "opacity", "key", "show"};

const std::vector<OverlayKeys>& overlay_kind_keys() {
  // In the order of OverlayKind (scene.h), as messages list them.
  static const std::vector<OverlayKeys> kinds = {
      {"trail", {"point", "samples", "dash", "width", "on_top", "dots", "dot", "hidden", "quaternion", "spokes", "head", "tail", "map", "shift", "ring"}},
      {"axes", {"length", "width", "on_top", "hidden", "inside"}},
      {"arrow", {"from", "to", "from_onto", "to_onto", "dash", "width", "on_top", "hidden", "inside", "quaternion", "shift"}},
      {"line", {"from", "to", "from_onto", "to_onto", "dash", "width", "on_top", "hidden", "inside", "quaternion", "marks", "dot", "shift"}},
      {"point", {"point", "point_onto", "dot", "on_top", "hidden", "quaternion", "t", "map", "shift", "ring"}},
      {"label", {"point", "point_onto", "text", "size", "align", "offset", "halo", "on_top", "hidden", "quaternion", "t", "for", "shift", "leader"}},
      {"text", {"text", "at", "size", "align", "halo", "for"}},
      {"arc", {"from", "to", "radius", "dash", "width", "on_top", "hidden", "long", "shift"}},
      {"gimbal", {"convention", "radius", "width", "hidden", "angles"}},
      {"ghost", {"t", "shift"}},
  };
  return kinds;
}

const std::vector<TableSpec>& scene_tables() {
  static const std::vector<TableSpec> tables = make_tables();
  return tables;
}

const TableSpec& table_spec(std::string_view name) {
  for (const TableSpec& t : scene_tables())
    if (t.name == name) return t;
  throw std::logic_error("no scene table is named \"" + std::string(name) + "\" (scenes/keys.cpp)");
}

std::vector<std::string> key_names(std::string_view table) {
  std::vector<std::string> out;
  for (const KeySpec& k : table_spec(table).keys) out.emplace_back(k.name);
  return out;
}

std::string scene_schema_json() {
  Json definitions = Json::object();
  for (const TableSpec& t : scene_tables())
    if (!t.name.empty()) definitions.set(std::string(t.name), table_schema(t));
  // An overlay takes the keys every overlay takes and its kind's own: one variant a kind,
  // told apart by its kind (draft-04's keywords only, which every TOML language server reads).
  Json variants = Json::array();
  for (const OverlayKeys& k : overlay_kind_keys()) {
    Json allowed = Json::object().set("kind", Json::object().set("enum", Json::array().push(std::string(k.kind))));
    for (std::string_view c : kOverlayCommonKeys)
      if (c != "kind") allowed.set(std::string(c), Json::object());
    for (std::string_view c : k.keys) allowed.set(std::string(c), Json::object());
    variants.push(Json::object().set("properties", std::move(allowed)).set("additionalProperties", false));
  }
  Json overlay = table_schema(table_spec("overlay"));
  overlay.set("required", Json::array().push("kind")).set("oneOf", std::move(variants));
  definitions.set("overlay", std::move(overlay));
  Json top = table_schema(scene_tables().front());
  top.set("$schema", "http://json-schema.org/draft-07/schema#")
      .set("$id", "https://kaiten.invalid/scene.schema.json")
      .set("title", "kaiten scene file")
      .set("description", "A kaiten scene (TOML): docs/reference/scenes.md says what each key means. Made by kaiten help --schema.")
      .set("definitions", std::move(definitions));
  return top.dump() + "\n";
}

}  // namespace kaiten::scenes
