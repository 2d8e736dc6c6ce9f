// Text for HTML pages (the verification report, the figures' gallery).
#pragma once

#include <string>

namespace kaiten {

// & < > " written as entities.
std::string html_escape(const std::string& text);

}  // namespace kaiten
