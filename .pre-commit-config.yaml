repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.6.9
    hooks:
      - id: ruff
      - id: ruff-format
  - repo: local
    hooks:
      - id: no-logs-or-videos
        name: keep MCAP logs and MP4 videos out of git
        entry: MCAP logs and MP4 videos belong in out/, not in git
        language: fail
        files: '\.(mcap|mp4)$'
