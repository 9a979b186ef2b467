# Running and judging: SPIR-V compilation, Vulkan and CPU runners, samples, comparison.
