mkdir -p s0 && printf 'rocket6 mc\n' >s0/.rocket6 && mkfifo s0/campaign.json
