# libs/story — scenes, where recognition and animation meet (thesis ch. 6): interaction placement
# (§6.2.2 method 1) walks characters into place with implicit actions synthesized from patterns
# (§6.4, recognition) and reads where they stand off the trajectory transfer (animation).
smd_add_library(story PUBLIC smd::smd smd::recognition smd::animation)
