eocal_add_test(NAME geo/rotation_test SOURCES rotation_test.cc LIBS eocal::geo)
eocal_add_test(NAME geo/model_test SOURCES model_test.cc LIBS eocal::geo)
eocal_add_test(NAME geo/wgs84_test SOURCES wgs84_test.cc LIBS eocal::geo)
eocal_add_test(NAME geo/pointing_test SOURCES pointing_test.cc LIBS eocal::geo)
# Ceres is only needed here for ceres::Jet, to prove the model compiles for it.
eocal_add_test(NAME geo/model_jet_test SOURCES model_jet_test.cc LIBS eocal::geo Ceres::ceres)
eocal_add_test(NAME geo/sensor_model_test SOURCES sensor_model_test.cc LIBS eocal::geo Ceres::ceres)
eocal_add_test(NAME geo/trajectory_test SOURCES trajectory_test.cc LIBS eocal::geo)
eocal_add_test(NAME geo/measured_quantity_test SOURCES measured_quantity_test.cc LIBS eocal::geo)
