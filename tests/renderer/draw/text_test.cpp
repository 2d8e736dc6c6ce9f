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
