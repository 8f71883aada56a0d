# vlm=gemini: Google Gemini through its OpenAI-compatible endpoint.
#   export GEMINI_API_KEY=...; skillnav eval vlm=gemini
# Other models: vlm.model=gemini-2.5-flash, or the paper's gemini-3-flash-preview
# (a thinking model: also set vlm.reasoning_effort=low so 500 tokens suffice).
backend: openai
base_url: https://generativelanguage.googleapis.com/v1beta/openai/
model: gemini-2.0-flash
api_key_env: GEMINI_API_KEY
require_key: true
temperature: 0.0
max_tokens: 500
reasoning_effort: null
timeout_s: 60.0
max_retries: 6                  # the free tier answers 429 often; the client backs off
image_format: jpeg
jpeg_quality: 90
image_width: null
hint_roles: [predict, plan]
cache: readwrite
cache_dir: null
prices:                         # gemini-2.0-flash list prices (the figures WMNav used); check yours
  input_per_m: 0.10
  output_per_m: 0.40
max_usd: 20.0                   # a safety stop; raise it for long runs
max_tokens_total: null
