# ct_mirror_terminal25_counterfactual2 with 8 counterfactual steps beside each flown one (the replay eight ninths not
# flown): nearer the coverage of the critic bench's widest data, where each UAV's action was drawn at four steps in
# five. The baseline critic only (a probe).
extends: ct_mirror_terminal25_counterfactual2
train: {counterfactual_actions: 8}
variants: [baseline]
