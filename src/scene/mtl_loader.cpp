// The MTL reader: statements into materials, and the mapping onto the Phong coefficients.
#include "scene/mtl_loader.h"

#include <charconv>
#include <cmath>
#include <map>

#include "scene/obj_lines.h"
#include "scene/warning_tally.h"
#include "scene/quote.h"

namespace rt {

namespace {

class MtlParser {
 public:
  MtlParser(const std::string& file, std::set<std::string>& warned, MtlRoom& room)
      : file_(file), warned_(warned), room_(room) {}

  MtlLibrary run(LineBlocks& blocks) {
    // One pass over the blocks, numbered as the file's lines and with its byte-order mark
    // looked at only at its start, as for OBJ.
    for_each_obj_statement(blocks, [&](const ObjStatement& words) -> std::optional<ParseError> {
      statement(words);
      return std::nullopt;
    });
    for (const auto& [kind, tally] : tallies_) tally.finish(out_.warnings, kind);
    return std::move(out_);
  }

 private:
  // A warning of `kind` (the line that ends a list of them says "and K more `kind`").
  void warn(const ObjWord& at, const char* kind, std::string message) {
    SourceLocation where{file_, at.line, at.column};
    if (tallies_[kind].list(where)) out_.warnings.push_back({std::move(where), std::move(message)});
  }
  void warn_once(const ObjWord& at, const std::string& kind, std::string message) {
    if (warned_.insert(kind).second) {
      out_.warnings.push_back({{file_, at.line, at.column}, std::move(message)});
    }
  }

  void statement(const ObjStatement& words);
  std::optional<double> number(const ObjWord& word);
  std::optional<Color> color(const ObjStatement& words);

  std::string file_;
  std::set<std::string>& warned_;
  MtlRoom& room_;
  MtlLibrary out_;
  std::map<std::string, WarningTally> tallies_;  // per kind of warning, in this file
  bool named_ = false;  // whether the open block has a name (statements go into it)
  bool left_out_ = false;  // whether the open block is past the room (its statements unread)
};

void MtlParser::statement(const ObjStatement& words) {
  const std::string_view keyword = words[0].text;
  if (keyword == "newmtl") {
    named_ = words.size() >= 2;
    left_out_ = false;
    if (!named_) {
      return warn(words[0], "newmtl without a name", "newmtl without a name: its block is ignored");
    }
    std::string name = rest_of_statement(words);
    // The room, before the block is kept: once a block passes it, so do all after it.
    if (!room_.full && (room_.blocks == 0 || name.size() > room_.name_bytes)) {
      room_.full = true;
      warn(words[0], "materials", too_many_materials_message());
    }
    if (room_.full) {
      named_ = false;
      left_out_ = true;
      return;
    }
    --room_.blocks;
    room_.name_bytes -= name.size();
    out_.materials.push_back({std::move(name), {}, {}, {}, {}});
    return;
  }
  if (left_out_) return;
  const bool read = keyword == "Kd" || keyword == "Ka" || keyword == "Ks" || keyword == "Ns";
  if (!read) {
    return warn_once(
        words[0], "mtl " + std::string(keyword),
        quoted_word(keyword) + " ignored: rayterm renders Kd, Ka, Ks and Ns (said once per kind)");
  }
  if (!named_) {
    return warn(words[0], "statements before any newmtl",
                quoted_word(keyword) + " before any newmtl: ignored");
  }
  MtlMaterial& m = out_.materials.back();
  if (keyword == "Ns") {
    if (words.size() != 2) return warn(words[0], "bad Ns", "Ns takes one number: ignored");
    const std::optional<double> ns = number(words[1]);
    if (ns && *ns < 0) {
      return warn(words[1], "negative values", "Ns must not be negative: ignored");
    }
    if (ns) m.ns = ns;
    return;
  }
  const std::optional<Color> c = color(words);
  if (!c) return;
  (keyword == "Kd" ? m.kd : keyword == "Ka" ? m.ka : m.ks) = c;
}

std::optional<double> MtlParser::number(const ObjWord& word) {
  double out = 0;
  const std::string_view s = word.text;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ec != std::errc{} || end != s.data() + s.size() || !std::isfinite(out)) {
    warn(word, "bad numbers", "bad number " + quoted_word(s) + ": its statement is ignored");
    return std::nullopt;
  }
  return out;
}

// `K? r g b`, or `K? r` for a grey; `spectral` and `xyz` forms are warned about once.
std::optional<Color> MtlParser::color(const ObjStatement& words) {
  const std::string keyword(words[0].text);
  if (words.size() > 1 && (words[1].text == "spectral" || words[1].text == "xyz")) {
    const std::string kind = keyword + " " + std::string(words[1].text);
    warn_once(words[1], "mtl " + kind,
              quoted_word(kind) + " ignored: rayterm reads colours as r g b (said once per kind)");
    return std::nullopt;
  }
  if (words.size() != 2 && words.size() != 4) {
    warn(words[0], "bad colours", keyword + " takes r g b (or one grey value): ignored");
    return std::nullopt;
  }
  Color c;
  for (int i = 0; i < 3; ++i) {
    const std::size_t at = words.size() == 2 ? 1 : static_cast<std::size_t>(i) + 1;
    const std::optional<double> x = number(words[at]);
    if (!x) return std::nullopt;
    if (*x < 0) {
      warn(words[at], "negative values", keyword + " must not be negative: ignored");
      return std::nullopt;
    }
    c[i] = *x;
  }
  return c;
}

double mean(const Color& c) { return (c.x + c.y + c.z) / 3.0; }

}  // namespace

MtlLibrary parse_mtl(std::string_view text, const std::string& file_name,
                     std::set<std::string>& warned) {
  LineBlocks blocks(text);
  return parse_mtl(blocks, file_name, warned);
}

MtlLibrary parse_mtl(LineBlocks& blocks, const std::string& file_name,
                     std::set<std::string>& warned, MtlRoom* room) {
  MtlRoom own;
  return MtlParser(file_name, warned, room ? *room : own).run(blocks);
}

Material to_material(const MtlMaterial& mtl, const Material& base) {
  Material m = base;
  m.name = mtl.name;
  if (mtl.kd) {
    m.color = *mtl.kd;
    m.diffuse = 1.0;
  }
  if (mtl.ka) m.ambient = mean(*mtl.ka);
  if (mtl.ks) m.specular = mean(*mtl.ks);
  if (mtl.ns) m.shininess = *mtl.ns;
  return m;
}

}  // namespace rt
