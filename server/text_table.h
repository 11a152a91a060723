#pragma once
/// Rows of cells as text with each column padded to its widest cell, for
/// people: the batch summary's table, `tessera jobs`. Widths count
/// characters, not bytes, so "×" and "–" line up.
#include <string>
#include <vector>

namespace tessera::server {

[[nodiscard]] std::string text_table(const std::vector<std::vector<std::string>>& rows);

}  // namespace tessera::server
