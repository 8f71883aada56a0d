# vlm=openai: any OpenAI-compatible chat-completions API (skillnav_core.vlm.openai_backend).
# Every key of OpenAIVLMConfig is here with its default; docs/vlm-backends.md explains them.
backend: openai
base_url: https://api.openai.com/v1
model: gpt-4o-mini
api_key_env: OPENAI_API_KEY     # NAME of the env var holding the key; the key never goes in a config
require_key: true               # false: send a placeholder key when the variable is unset (local servers)
temperature: 0.0
max_tokens: 500
reasoning_effort: null          # none|minimal|low|medium|high for thinking models; null: not sent
timeout_s: 60.0                 # per request, seconds (the client's own timeout)
max_retries: 4                  # the client retries timeouts, connection errors, 408/409/429/5xx
image_format: jpeg              # jpeg | png
jpeg_quality: 90
image_width: null               # resize each view to this width before sending; null: as rendered
hint_roles: [predict, plan]     # roles whose prompt carries the experience hints (as in the paper)
cache: readwrite                # off | read | readwrite (default): on-disk reply cache
cache_dir: null                 # null: $SKILLNAV_CACHE_DIR, else $XDG_CACHE_HOME/skillnav/vlm, else ~/.cache/skillnav/vlm
prices:                         # USD per 1M tokens, for the Budget and the cost report
  input_per_m: 0.0
  output_per_m: 0.0
max_usd: null                   # stop the run once this much is spent (cache hits are free)
max_tokens_total: null          # stop the run after this many billed tokens
