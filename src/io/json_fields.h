#pragma once

// Checked access to the fields of BOP's JSON files, shared by the io readers.
// Every function throws posesynth::Error whose message starts with `where`
// (the file and, when known, the image and instance) and names the key.

#include <array>
#include <nlohmann/json.hpp>
#include <string>

namespace posesynth {
namespace json_fields {

// Parses the file; throws when it is missing, empty or not JSON, and when
// its top level is not an object.
nlohmann::json ReadObject(const std::string& path);

// Writes `body` to path (parent directories created), throwing on failure.
void WriteText(const std::string& path, const std::string& body);

// The image id of a top-level key ("8" -> 8).
int ParseImageId(const std::string& key, const std::string& where);

const nlohmann::json& Field(const nlohmann::json& object,
                            const std::string& key, const std::string& where);
// A finite number.
double Number(const nlohmann::json& value, const std::string& key,
              const std::string& where);
// An integer (a number without fractional part).
int Integer(const nlohmann::json& value, const std::string& key,
            const std::string& where);

// N finite numbers: `array` is the value of `key`.
template <size_t N>
std::array<double, N> Numbers(const nlohmann::json& array,
                              const std::string& key, const std::string& where);
// The same for the field `key` of `object`.
template <size_t N>
std::array<double, N> NumberArray(const nlohmann::json& object,
                                  const std::string& key,
                                  const std::string& where);
template <size_t N>
std::array<int, N> IntegerArray(const nlohmann::json& object,
                                const std::string& key,
                                const std::string& where);

// "path: image 8, instance 2"
std::string Where(const std::string& path, int im_id, int instance = -1);

}  // namespace json_fields
}  // namespace posesynth
