// Text for HTML pages (the verification report, the figures' gallery): text and attribute
// values escaped, and the URLs and ids a page builds from file names made in one place, so
// that no name (javascript:alert(1).toml, "a b#c?.png", <script>) reads as anything but
// itself: never a scheme, a query, a fragment, a tag or the end of an attribute.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace kaiten {

// & < > " written as entities.
std::string html_escape(const std::string& text);

// Percent-encoding (RFC 3986, 2.1): every byte but the unreserved ones (A-Z a-z 0-9 - . _ ~)
// and '/' written as %XX, UTF-8 and bytes that are not UTF-8 alike. ':' is always encoded,
// so no encoded path can start with a scheme (RFC 3986, 4.2: a relative path's first
// segment holds no colon); '?', '#', '%', '\' and spaces are encoded too.
std::string percent_encode(std::string_view bytes);

// The value of an href or src attribute that leads to `target`, ready to be written between
// double quotes: a relative path is percent-encoded segment by segment, '/' kept between
// them ("images/0001-actual.png", "../scenes/a%20b.toml", "frames/" for a folder); an
// absolute one becomes a file: URL (file:///home/a%20b/x.png), never a path a browser
// would read against the page's host. Every page kaiten writes makes its links with it.
std::string url_attribute(const std::filesystem::path& target);

// The value of an id attribute for a name, ready between double quotes: the name
// percent-encoded (an id holds no space, and "#" + the id is a fragment that finds it).
std::string id_attribute(std::string_view name);

}  // namespace kaiten
