set terminal svg size 900,520 dynamic font 'sans,12'
set output 'docs/figures/figure4.svg'
set title "Figure 4: VPG with and without baseline"
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key bottom right
set grid
set logscale x
set style fill transparent solid 0.2 noborder
plot 'docs/figures/figure4.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, 'docs/figures/figure4.dat' index 0 using 1:2 with lines lw 2 lc 1 title 'table2-vpg-gd-0.2', \
     'docs/figures/figure4.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, 'docs/figures/figure4.dat' index 1 using 1:2 with lines lw 2 lc 2 title 'table2-vpg-gd-0.2-matched', \
     'docs/figures/figure4.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, 'docs/figures/figure4.dat' index 2 using 1:2 with lines lw 2 lc 3 title 'table2-vpg-gd-nobaseline-0.03-matched', \
     'docs/figures/figure4.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, 'docs/figures/figure4.dat' index 3 using 1:2 with lines lw 2 lc 4 title 'table2-vpg-rprop', \
     'docs/figures/figure4.dat' index 4 using 1:3:4 with filledcurves lc 5 notitle, 'docs/figures/figure4.dat' index 4 using 1:2 with lines lw 2 lc 5 title 'table2-vpg-rprop-nobaseline'
