set terminal svg size 900,520 dynamic font 'sans,12'
set output 'docs/figures/figure4b.svg'
set title "VPG-GD learning rates, step_mean scaling (matched)"
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key bottom right
set grid
set logscale x
set style fill transparent solid 0.2 noborder
plot 'docs/figures/figure4b.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, 'docs/figures/figure4b.dat' index 0 using 1:2 with lines lw 2 lc 1 title 'table2-vpg-gd-0.02-matched', \
     'docs/figures/figure4b.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, 'docs/figures/figure4b.dat' index 1 using 1:2 with lines lw 2 lc 2 title 'table2-vpg-gd-0.2-matched', \
     'docs/figures/figure4b.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, 'docs/figures/figure4b.dat' index 2 using 1:2 with lines lw 2 lc 3 title 'table2-vpg-gd-2.0-matched', \
     'docs/figures/figure4b.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, 'docs/figures/figure4b.dat' index 3 using 1:2 with lines lw 2 lc 4 title 'question-vpg-gd-2.0-learn-sigma', \
     'docs/figures/figure4b.dat' index 4 using 1:3:4 with filledcurves lc 5 notitle, 'docs/figures/figure4b.dat' index 4 using 1:2 with lines lw 2 lc 5 title 'question-vpg-gd-2.0-loo'
