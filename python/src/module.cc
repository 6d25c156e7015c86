// The compiled part of the axzb Python package (python/axzb/__init__.py
// re-exports it). Thin: conversions between numpy and the library's types,
// then a call of the library, as the CLI's subcommands are.
#include "bindings.h"

PYBIND11_MODULE(_axzb, m) {
  m.doc() = "axzb: simultaneous robot-world and hand-eye calibration, A_i X = Z B_i (compiled core)";
  axzb::python::BindUncertainty(m);
  axzb::python::BindCertificate(m);
  axzb::python::BindCalibrate(m);
  axzb::python::BindSimulation(m);
  axzb::python::BindImages(m);
  axzb::python::BindConventions(m);
  axzb::python::BindPlan(m);
}
