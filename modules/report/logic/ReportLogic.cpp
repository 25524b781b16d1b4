// The report logic's sources are the other files of this folder (the library's GLOB).
