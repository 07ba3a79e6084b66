#include "json_fields.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace json_fields {
namespace {

std::string TypeName(const nlohmann::json& value) { return value.type_name(); }

// Checks that `array` is an array of N elements, naming the key otherwise.
void CheckArray(const nlohmann::json& array, size_t n, const std::string& key,
                const std::string& where) {
  if (!array.is_array()) {
    throw Error(where + ": '" + key + "' is " + TypeName(array) +
                ", expected an array of " + std::to_string(n) + " numbers");
  }
  if (array.size() != n) {
    throw Error(where + ": '" + key + "' has " + std::to_string(array.size()) +
                " values, expected " + std::to_string(n));
  }
}

}  // namespace

nlohmann::json ReadObject(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw Error(path + ": file missing");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": cannot be opened");
  std::stringstream text;
  text << file.rdbuf();
  const std::string content = text.str();
  if (content.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw Error(path + ": file is empty");
  }
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(content);
  } catch (const nlohmann::json::parse_error& e) {
    const bool has_nan = content.find("NaN") != std::string::npos ||
                         content.find("Infinity") != std::string::npos;
    throw Error(path + ": not valid JSON" +
                (has_nan ? std::string(", NaN or Infinity is no JSON number")
                         : std::string()) +
                " (" + e.what() + ")");
  } catch (const nlohmann::json::out_of_range& e) {
    throw Error(path + ": a number is beyond the range of a double (" +
                e.what() + ")");
  }
  if (!json.is_object()) {
    throw Error(path + ": top level is " + TypeName(json) +
                ", expected an object");
  }
  return json;
}

void WriteText(const std::string& path, const std::string& body) {
  WriteFileAtomically(path, body);
}

int ParseImageId(const std::string& key, const std::string& where) {
  size_t end = 0;
  long id = -1;
  try {
    id = std::stol(key, &end);
  } catch (const std::exception&) {
    end = 0;
  }
  if (key.empty() || end != key.size() || id < 0 || id > 0x7fffffff) {
    throw Error(where + ": image id '" + key +
                "' is not a non-negative integer");
  }
  return static_cast<int>(id);
}

const nlohmann::json& Field(const nlohmann::json& object,
                            const std::string& key, const std::string& where) {
  if (!object.is_object()) {
    throw Error(where + ": is " + TypeName(object) +
                ", expected an object with '" + key + "'");
  }
  const auto it = object.find(key);
  if (it == object.end()) throw Error(where + ": key '" + key + "' missing");
  return *it;
}

double Number(const nlohmann::json& value, const std::string& key,
              const std::string& where) {
  if (!value.is_number()) {
    throw Error(where + ": '" + key + "' has a value that is " +
                TypeName(value) + " (" + value.dump() + "), expected a number");
  }
  const double number = value.get<double>();
  if (!std::isfinite(number)) {
    throw Error(where + ": '" + key + "' is not finite");
  }
  return number;
}

int Integer(const nlohmann::json& value, const std::string& key,
            const std::string& where) {
  const double number = Number(value, key, where);
  if (number != std::floor(number) || std::abs(number) > 2147483647.0) {
    throw Error(where + ": '" + key + "' is " + value.dump() +
                ", expected an integer");
  }
  return static_cast<int>(number);
}

template <size_t N>
std::array<double, N> Numbers(const nlohmann::json& array,
                              const std::string& key,
                              const std::string& where) {
  CheckArray(array, N, key, where);
  std::array<double, N> values;
  for (size_t i = 0; i < N; ++i) values[i] = Number(array[i], key, where);
  return values;
}

template <size_t N>
std::array<double, N> NumberArray(const nlohmann::json& object,
                                  const std::string& key,
                                  const std::string& where) {
  return Numbers<N>(Field(object, key, where), key, where);
}

template <size_t N>
std::array<int, N> IntegerArray(const nlohmann::json& object,
                                const std::string& key,
                                const std::string& where) {
  const nlohmann::json& array = Field(object, key, where);
  CheckArray(array, N, key, where);
  std::array<int, N> values;
  for (size_t i = 0; i < N; ++i) values[i] = Integer(array[i], key, where);
  return values;
}

template std::array<double, 3> NumberArray<3>(const nlohmann::json&,
                                              const std::string&,
                                              const std::string&);
template std::array<double, 9> NumberArray<9>(const nlohmann::json&,
                                              const std::string&,
                                              const std::string&);
template std::array<double, 16> Numbers<16>(const nlohmann::json&,
                                            const std::string&,
                                            const std::string&);
template std::array<int, 4> IntegerArray<4>(const nlohmann::json&,
                                            const std::string&,
                                            const std::string&);

std::string Where(const std::string& path, int im_id, int instance) {
  std::string where = path + ": image " + std::to_string(im_id);
  if (instance >= 0) where += ", instance " + std::to_string(instance);
  return where;
}

}  // namespace json_fields
}  // namespace posesynth
