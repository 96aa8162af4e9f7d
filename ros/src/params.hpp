#pragma once
/// Typed, checked private parameters (~name) of the dwell ROS nodes. A value of
/// the wrong type, or out of its range, is a ParamError whose one line names the
/// parameter, the value and what was expected; an unknown ~parameter (a typo)
/// is one too. Used by dwell_node.cpp and dwell_sim_node.cpp only.

#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "node_api.hpp"

namespace dwell::ros_bridge {

class Params {
 public:
  explicit Params(const ros::NodeHandle& private_handle) : nh_(private_handle) {}

  std::string String(const std::string& name, const std::string& fallback) {
    XmlRpc::XmlRpcValue v;
    if (!Fetch(name, v)) return fallback;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString) throw Bad(name, v, "a string");
    return static_cast<std::string>(v);
  }
  std::string RequiredString(const std::string& name, const std::string& expected) {
    XmlRpc::XmlRpcValue v;
    if (!Fetch(name, v)) throw ParamError(fmt::format("~{} is not set; expected {}", name, expected));
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString || static_cast<std::string>(v).empty()) {
      throw Bad(name, v, expected);
    }
    return static_cast<std::string>(v);
  }
  bool Bool(const std::string& name, bool fallback) {
    XmlRpc::XmlRpcValue v;
    if (!Fetch(name, v)) return fallback;
    if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) throw Bad(name, v, "true or false");
    return static_cast<bool>(v);
  }
  /// An integer >= `min`.
  int Int(const std::string& name, int fallback, int min) {
    XmlRpc::XmlRpcValue v;
    if (!Fetch(name, v)) return fallback;
    const std::string expected = fmt::format("an integer >= {}", min);
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt || static_cast<int>(v) < min) throw Bad(name, v, expected);
    return static_cast<int>(v);
  }
  /// A finite number accepted by `ok`, described by `expected` ("> 0").
  template <class Rule>
  double Double(const std::string& name, double fallback, Rule ok, const std::string& expected) {
    XmlRpc::XmlRpcValue v;
    if (!Fetch(name, v)) return fallback;
    double value = 0.0;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      value = static_cast<double>(v);
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      value = static_cast<int>(v);
    } else {
      throw Bad(name, v, "a number " + expected);
    }
    if (!std::isfinite(value) || !ok(value)) throw Bad(name, v, "a number " + expected);
    return value;
  }
  std::vector<std::string> StringList(const std::string& name) {
    XmlRpc::XmlRpcValue v;
    if (!Fetch(name, v)) return {};
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) throw Bad(name, v, "a list of strings");
    std::vector<std::string> out;
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString) throw Bad(name, v, "a list of strings");
      out.push_back(static_cast<std::string>(v[i]));
    }
    return out;
  }

  /// A list of numbers (integers or doubles; the values' rules are the caller's).
  std::vector<double> DoubleList(const std::string& name) {
    XmlRpc::XmlRpcValue v;
    if (!Fetch(name, v)) return {};
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) throw Bad(name, v, "a list of numbers");
    std::vector<double> out;
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() == XmlRpc::XmlRpcValue::TypeDouble) {
        out.push_back(static_cast<double>(v[i]));
      } else if (v[i].getType() == XmlRpc::XmlRpcValue::TypeInt) {
        out.push_back(static_cast<int>(v[i]));
      } else {
        throw Bad(name, v, "a list of numbers");
      }
    }
    return out;
  }

  /// Throws for a ~parameter that was set but never read (a misspelt name).
  void RejectUnknown() const {
    std::vector<std::string> names;
    ros::param::getParamNames(names);
    const std::string prefix = nh_.getNamespace() + "/";
    for (const std::string& full : names) {
      if (full.rfind(prefix, 0) != 0) continue;
      std::string name = full.substr(prefix.size());
      name = name.substr(0, name.find('/'));
      if (std::find(read_.begin(), read_.end(), name) == read_.end()) {
        std::string known;
        for (const std::string& r : read_) known += (known.empty() ? "~" : ", ~") + r;
        throw ParamError(fmt::format("~{}: unknown parameter; expected one of {}", name, known));
      }
    }
  }

 private:
  bool Fetch(const std::string& name, XmlRpc::XmlRpcValue& v) {
    read_.push_back(name);
    return nh_.getParam(name, v);
  }
  static ParamError Bad(const std::string& name, XmlRpc::XmlRpcValue& v, const std::string& expected) {
    std::ostringstream text;
    v.write(text);
    std::string shown = text.str();
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString) shown = "'" + shown + "'";
    return ParamError(fmt::format("~{} = {}; expected {}", name, shown, expected));
  }

  ros::NodeHandle nh_;
  std::vector<std::string> read_;
};

}  // namespace dwell::ros_bridge
