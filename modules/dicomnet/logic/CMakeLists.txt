# viren_dicomnet_logic: the local study database (SQLite through Qt SQL, StudyDb.h) and DICOM
# networking with PACS nodes on DCMTK (Dimse.h). QtCore and QtSql, never QtGui or QtWidgets.
file(GLOB DICOMNET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_dicomnet_logic SHARED ${DICOMNET_SOURCES})
target_include_directories(viren_dicomnet_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_dicomnet_logic PUBLIC viren_core Qt5::Core
  PRIVATE Qt5::Sql DCMTK::dcmnet DCMTK::dcmdata DCMTK::oflog DCMTK::ofstd)
install(TARGETS viren_dicomnet_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
