# The fuzz targets: NAME=LIBRARY, one tests/fuzz/fuzz_NAME.cpp and one seed corpus
# tests/fuzz/corpus/NAME each (scripts/fuzz runs them, CTest replays the corpora).
set(SMD_FUZZ_TARGETS
  take=smd::smd stream=smd::smd library=smd::smd actions=smd::smd
  script=smd::recognition profile=smd::recognition
  stages=smd::animation partition=smd::animation rig=smd::animation bvh=smd::animation gltf=smd::animation
  laban_model=smd::laban hmm=smd::laban
  stream_live=smd::devices osc=smd::devices)
