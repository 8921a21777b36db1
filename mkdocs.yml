# The documentation site: `.venv/bin/pip install -e ".[docs]"`, then `.venv/bin/mkdocs serve` to read it
# at http://127.0.0.1:8000, or `.venv/bin/mkdocs build --strict` (what CI runs) to write site/.
site_name: gesture-gym
site_description: Steer Gymnasium envs with your hand and play against a DDPG agent trained by the same app.
docs_dir: docs
site_dir: site
use_directory_urls: false  # the built pages open from disk too (file://), as a teacher may keep them
strict: true

theme:
  name: material
  font: false  # system fonts: nothing is fetched from the network
  palette:
    primary: indigo
    accent: amber
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy

extra_css:
  - stylesheets/print.css

markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - pymdownx.superfences

validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

exclude_docs: |
  screens/shoot.py

nav:
  - Home: index.md
  - Install: install.md
  - Teach with it:
      - The 45-minute lesson: teach/lesson-plan.md
      - Before class, the doctor: doctor.md
      - After class, the report: teach/report.md
      - What is kept of a class: data.md
      - What the screens say: classroom.md
      - The game: play.md
      - The whole class at once: classroom-server.md
      - Ratings and matchmaking: ratings.md
      - The envs:
          - All envs: envs/index.md
          - Pendulum: envs/pendulum.md
          - CartPole: envs/cartpole.md
          - The CSTR: envs/cstr.md
          - HVAC: envs/hvac.md
          - MountainCar: envs/mountaincar.md
          - Acrobot: envs/acrobot.md
          - LunarLander: envs/lunarlander.md
          - BipedalWalker: envs/bipedalwalker.md
  - Students:
      - Bring your own agent: students/own-agent.md
      - The league: students/league.md
      - The sweep lesson: students/sweeps.md
      - Training the agent: train.md
      - Replay, demo, record: replay.md
  - Reference:
      - Commands and flags: reference/commands.md
      - Keys and gestures: reference/keys.md
      - Files and folders: reference/files.md
      - Errors and exit codes: errors.md
  - How it works:
      - Architecture: how-it-works/architecture.md
      - How a hand becomes an action: how-it-works/hand.md
      - The training service: training.md
  - Experiments:
      - The master policy: experiments/master.md
      - The delay table: experiments/delay.md
      - The contest ladder: experiments/ladder.md
      - Mutation testing: experiments/mutation.md
      - Sweep figures: experiments/sweeps.md
      - Speed: experiments/speed.md
