# vlm=qwen_vllm: Qwen2.5-VL served by vLLM on this machine.
#   vllm serve Qwen/Qwen2.5-VL-7B-Instruct --port 8000
#   skillnav eval vlm=qwen_vllm
# vLLM accepts any key unless started with --api-key; with require_key false an
# unset VLLM_API_KEY sends the placeholder "EMPTY".
backend: openai
base_url: http://localhost:8000/v1
model: Qwen/Qwen2.5-VL-7B-Instruct
api_key_env: VLLM_API_KEY
require_key: false
temperature: 0.0
max_tokens: 500
reasoning_effort: null
timeout_s: 120.0                # a local GPU can be slow on a six-view grid
max_retries: 3
image_format: jpeg
jpeg_quality: 90
image_width: null
hint_roles: [predict, plan]
cache: readwrite
cache_dir: null
prices:                         # self-hosted: no per-token price
  input_per_m: 0.0
  output_per_m: 0.0
max_usd: null
max_tokens_total: null
