// The parts of the _axzb extension, one Bind function per group of the
// library's entry points. Adding a group (plan, check) is one file
// bind_<name>.cc with its Bind function, one declaration here and one call
// in module.cc; python/axzb/__init__.py re-exports it and __init__.pyi
// types it.
#ifndef AXZB_PYTHON_BINDINGS_H_
#define AXZB_PYTHON_BINDINGS_H_

#include <pybind11/pybind11.h>

namespace axzb::python {

void BindUncertainty(pybind11::module_& m);  // axzb.Uncertainty (before its users)
void BindCertificate(pybind11::module_& m);  // axzb.Certificate, certify (before calibrate)
void BindCalibrate(pybind11::module_& m);    // calibrate, methods, cramer_rao_bound
void BindSimulation(pybind11::module_& m);   // simulate, study
void BindImages(pybind11::module_& m);       // calibrate_images
void BindConventions(pybind11::module_& m);  // from_opencv, to_opencv, quaternions
void BindPlan(pybind11::module_& m);         // plan, check, update

}  // namespace axzb::python

#endif  // AXZB_PYTHON_BINDINGS_H_
