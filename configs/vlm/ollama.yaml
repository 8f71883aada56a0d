# vlm=ollama: a vision model served by Ollama's OpenAI-compatible API.
#   ollama pull qwen2.5vl:7b && ollama serve
#   skillnav eval vlm=ollama
# Ollama ignores the key; with require_key false an unset OLLAMA_API_KEY sends "EMPTY".
backend: openai
base_url: http://localhost:11434/v1
model: qwen2.5vl:7b
api_key_env: OLLAMA_API_KEY
require_key: false
temperature: 0.0
max_tokens: 500
reasoning_effort: null
timeout_s: 180.0                # the first request also loads the model
max_retries: 2
image_format: jpeg
jpeg_quality: 90
image_width: null
hint_roles: [predict, plan]
cache: readwrite
cache_dir: null
prices:
  input_per_m: 0.0
  output_per_m: 0.0
max_usd: null
max_tokens_total: null
