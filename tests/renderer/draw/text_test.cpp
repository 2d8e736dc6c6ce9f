// kaiten's text markup written as HTML (renderer/draw/text.h's markup_html), for the gallery.
#include "renderer/draw/text.h"

#include "test_support.h"

using namespace kaiten;

TEST_CASE("markup_html: a one-character subscript or superscript takes a whole UTF-8 character", "[text][html]") {
  CHECK(markup_html("q_é") == "q<sub>é</sub>");                // two bytes
  CHECK(markup_html("r_∥ + r_⊥") == "r<sub>∥</sub> + r<sub>⊥</sub>");  // three
  CHECK(markup_html("x^𝑛!") == "x<sup>𝑛</sup>!");                  // four
  CHECK(markup_html("q_1 q_{12}") == "q<sub>1</sub> q<sub>12</sub>");
  CHECK(markup_html("q_\\theta.") == "q<sub>θ</sub>.");             // a symbol, whole
  CHECK(markup_html("a_\\_b") == "a<sub>_</sub>b");
  CHECK(markup_html("\\é") == "é");                              // an escaped character, whole
  CHECK(markup_html("x_<") == "x<sub>&lt;</sub>");
  CHECK(markup_html("x_") == "x_");
}

TEST_CASE("markup_html: a vector is bold", "[text][html]") {
  CHECK(markup_html("\\vec{v}_{1} × \\vec{r}") == "<b>v</b><sub>1</sub> × <b>r</b>");
  CHECK(markup_html("\\vec{\\theta}") == "<b>θ</b>");
}

TEST_CASE("text: a vector in vec markup is set in DejaVu Sans Bold, heavier and wider than v, and its group is checked", "[text][bold]") {
  const Typesetter& text = Typesetter::standard();
  TextStyle s;
  s.size = 40;
  CHECK(text.measure("\\vec{v}", s).width > text.measure("v", s).width);
  CHECK(text.measure("\\vec{r}_{\\perp}", s).width == Approx(text.measure("\\vec{r}", s).width + text.measure("_{\\perp}", s).width).margin(0.01));
  // The ink: the same letter, more of it.
  const auto ink = [&](const char* t) {
    Canvas c(120, 80);
    text.draw(c, {10, 60}, t, s);
    double dark = 0;
    for (int y = 0; y < 80; ++y)
      for (int x = 0; x < 120; ++x) dark += 1.0 - c.pixel(x, y).x;
    return dark;
  };
  CHECK(ink("\\vec{v}") > 1.3 * ink("v"));
  CHECK_THROWS_WITH(text.measure("\\vec{r_{x}}", s), Catch::Contains("\\vec{...} holds letters and symbols only"));
  CHECK_THROWS_WITH(text.measure("\\vec{v", s), Catch::Contains("unclosed {"));
  CHECK_THROWS_WITH(text.measure("\\vec{\\nothing}", s), Catch::Contains("unknown symbol \\nothing"));
  CHECK_THROWS_WITH(text.measure("a \\vec{} b", s), Catch::Contains("\\vec{} holds no letter"));
}
