# Word budget of each page of the built book: the words of its article text (the main
# column, code blocks left out), counted by tests/test_word_budget.py on _build/html.
# Issue 30 asks the main chapters for at most about 20,000 words in all; the budgets below
# are today's counts with a little room (measured 2026-12-25: 37,283 words in the main
# chapters, from 59,223 before the per-claim blocks, the criteria texts, the v1/v2 records
# and the per-cell physics tables moved to appendix pages). Lower them as chapters shrink;
# a page over its budget, or a page not named here, fails the test.
main_total: 38500
pages:
  index: 10
  intro: 3100
  model_controllers: 1400
  convergence: 650
  robot_model: 3700
  monte_carlo: 3350
  experiments: 3650
  maps: 8300
  reproduction: 3300
  why_c3: 2400
  errata: 1300
  studies: 1350
  own_controller: 1850
  rerunning: 1500
  reproducibility: 2300
  figure_map: 400
# Pages without a budget: the API reference, the source page, the appendix of executed
# notebooks and the records moved out of the chapters.
appendix: [api, source, appendix, claim_details, criteria_records, physics_cells]
