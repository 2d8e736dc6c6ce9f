// Text and URLs for HTML pages (renderer/io/html.h): the one way the gallery and the report
// turn a file's name into an href, a src or an id.
#include "renderer/io/html.h"

#include "test_support.h"

using namespace kaiten;

TEST_CASE("html: escape writes & < > \" as entities and nothing else", "[html]") {
  CHECK(html_escape("a<b>&\"c\"'d") == "a&lt;b&gt;&amp;&quot;c&quot;'d");
  CHECK(html_escape("") == "");
  CHECK(html_escape("café") == "café");
}

TEST_CASE("html: percent_encode keeps the unreserved bytes and '/', and encodes every other", "[html][url]") {
  CHECK(percent_encode("AZaz09-._~/") == "AZaz09-._~/");
  CHECK(percent_encode("a b%c#d?e&f=g+h") == "a%20b%25c%23d%3Fe%26f%3Dg%2Bh");
  CHECK(percent_encode(":@!$'()*,;[]") == "%3A%40%21%24%27%28%29%2A%2C%3B%5B%5D");
  CHECK(percent_encode("\"<>\\`{|}^") == "%22%3C%3E%5C%60%7B%7C%7D%5E");
  CHECK(percent_encode("\n\t\x7f") == "%0A%09%7F");
  CHECK(percent_encode("café") == "caf%C3%A9");                     // UTF-8, byte by byte
  CHECK(percent_encode("\xff\xfe") == "%FF%FE");                   // bytes that are not UTF-8 too
  CHECK(percent_encode(std::string_view("a\0b", 3)) == "a%00b");   // and a NUL
}

TEST_CASE("html: a relative URL never starts with a scheme, a host, a query or a fragment", "[html][url]") {
  CHECK(url_attribute("javascript:alert(document.title).png") == "javascript%3Aalert%28document.title%29.png");
  CHECK(url_attribute("data:text/html,x") == "data%3Atext/html%2Cx");
  CHECK(url_attribute("vbscript:x/y.png") == "vbscript%3Ax/y.png");
  CHECK(url_attribute("\\\\example.com\\x.png") == "%5C%5Cexample.com%5Cx.png");  // not //example.com/x.png
  CHECK(url_attribute("?x=1.png") == "%3Fx%3D1.png");
  CHECK(url_attribute("#top.png") == "%23top.png");
  // Whatever the bytes, the value holds only unreserved bytes, '/' and %XX: nothing HTML reads
  // as the end of the attribute or an entity, nothing a URL reads as a scheme, query or fragment.
  std::string every;
  for (int b = 1; b < 256; ++b) every += char(b);
  const std::string url = url_attribute(every);
  CHECK(url.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-._~/%") == std::string::npos);
}

TEST_CASE("html: a relative path keeps its folders, '..' and a folder's trailing slash", "[html][url]") {
  CHECK(url_attribute("images/0001-actual.png") == "images/0001-actual.png");
  CHECK(url_attribute("../scenes/a b.toml") == "../scenes/a%20b.toml");
  CHECK(url_attribute("fig 1/") == "fig%201/");
  CHECK(url_attribute(std::filesystem::path("fig 1") / "sheet.png") == "fig%201/sheet.png");
  CHECK(url_attribute("a \"q\" <b>&.png") == "a%20%22q%22%20%3Cb%3E%26.png");
}

TEST_CASE("html: an absolute path becomes a file: URL with one slash between folders", "[html][url]") {
  CHECK(url_attribute("/home/a b/café.toml") == "file:///home/a%20b/caf%C3%A9.toml");
  CHECK(url_attribute("/srv/javascript:x.toml") == "file:///srv/javascript%3Ax.toml");
  CHECK(url_attribute("//example.com/x.png") == "file:///example.com/x.png");  // a path, never the host example.com
  CHECK(url_attribute("/a//b///c.png") == "file:///a/b/c.png");
  CHECK(url_attribute("/") == "file:///");
}

TEST_CASE("html: an id is the name percent-encoded, with no space, quote or markup", "[html][url]") {
  CHECK(id_attribute("fig04-multiplication-table") == "fig04-multiplication-table");
  CHECK(id_attribute("sub/f.png") == "sub/f.png");
  CHECK(id_attribute("javascript:alert(1)") == "javascript%3Aalert%281%29");
  CHECK(id_attribute("a b\"><script>") == "a%20b%22%3E%3Cscript%3E");
  CHECK(id_attribute("café") == "caf%C3%A9");
}
